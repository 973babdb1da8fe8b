// Scene files: TOML (toml++) into Scene, every value checked where it stands in the file.
#include "scene/load.h"

#include "scene/mesh.h"
#include "scene/ranges.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

namespace lightlab::scene {

namespace {

constexpr std::uintmax_t kMaxFileBytes = 16u << 20;  // a scene is a few kB; refuse the absurd

// ---------------------------------------------------------------------------------------------
// Formatting helpers

std::string number(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);  // shortest round trip
  return std::string(buffer, result.ptr);
}

// A value as stored (float): 0.1 prints as 0.1, not 0.100000001.
std::string number(float v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

template <int N>
std::string tuple(const glm::vec<N, float>& v) {
  std::string s = "(";
  for (int i = 0; i < N; ++i) s += (i ? ", " : "") + number(v[i]);
  return s + ")";
}

std::string typeName(toml::node_type type) {
  switch (type) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string element(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

// A `[` that the text never closes before line `errorLine`: toml++ reports it where the next
// line starts (the array may go on there), at 24:1 for a `]` missing on line 23. Found by a
// scan that skips strings and comments and follows the table headers, so that the diagnostic
// can point at the line where the `]` is missing, with the key's path.
struct Unclosed {
  std::size_t line = 0, column = 0;  // where the `[` is (1-based)
  std::size_t endColumn = 0;         // just after the last character of that line's content
  std::string path;                  // "lights[0].position", or the header's table "lights"
  bool header = false;               // a table header ("[lights" without its "]")
};

std::optional<Unclosed> unclosedBracket(std::string_view text, std::size_t errorLine) {
  struct Open {
    Unclosed where;
  };
  std::vector<Open> open;
  std::string table;                               // the table the current header opened
  std::map<std::string, std::size_t> arrayTables;  // [[name]] seen so far, per name
  std::size_t line = 1;
  std::size_t pos = 0;
  std::size_t errorPos = std::string_view::npos;
  while (pos < text.size() && line <= errorLine) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string_view l = text.substr(pos, eol - pos);
    if (line == errorLine) {  // only a header left open on the line toml++ stopped on
      errorPos = pos;
      if (!open.empty()) break;
    }
    // The content's end: the line without its comment and trailing blanks (strings aside).
    std::size_t end = 0;
    bool inString = false;
    char quote = 0;
    std::size_t keyStart = std::string_view::npos;
    std::string key;
    for (std::size_t i = 0; i < l.size(); ++i) {
      const char c = l[i];
      if (inString) {
        if (c == '\\' && quote == '"')
          ++i;
        else if (c == quote)
          inString = false;
        end = i + 1;
        continue;
      }
      if (c == '#') break;
      if (c == '"' || c == '\'') {
        inString = true;
        quote = c;
      } else if (c == '[') {
        if (open.empty() && l.find_first_not_of(" \t") == i) {  // a table header
          const bool arrayOfTables = i + 1 < l.size() && l[i + 1] == '[';
          const std::size_t close = l.find(']', i);
          std::string name(l.substr(
              i + (arrayOfTables ? 2 : 1),
              (close == std::string_view::npos ? l.size() : close) - i - (arrayOfTables ? 2 : 1)));
          if (const std::size_t hash = name.find('#'); hash != std::string::npos) name.resize(hash);
          while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
          while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.erase(0, 1);
          if (close == std::string_view::npos) {
            Unclosed u;
            u.line = line;
            u.column = i + 1;
            u.endColumn = i + 1 + (arrayOfTables ? 2 : 1) + name.size();
            u.path = name;
            u.header = true;
            return u;
          }
          table = arrayOfTables ? element(name, arrayTables[name]++) : name;
          i = close;
          end = i + 1;
          continue;
        }
        if (line == errorLine) continue;  // toml++ saw this line: its own message stands
        Unclosed u;
        u.line = line;
        u.column = i + 1;
        if (open.empty()) {
          if (keyStart != std::string_view::npos) {
            key = std::string(l.substr(keyStart, i - keyStart));
            if (const std::size_t eq = key.find('='); eq != std::string::npos) key.resize(eq);
            while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
          }
          u.path = child(table, key);
        } else {
          u.path = open.back().where.path;
        }
        open.push_back({u});
      } else if (c == ']') {
        if (!open.empty()) open.pop_back();
      } else if (keyStart == std::string_view::npos && c != ' ' && c != '\t' && open.empty()) {
        keyStart = i;
      }
      if (c != ' ' && c != '\t') end = i + 1;
    }
    if (!open.empty() && open.back().where.line == line) {
      for (auto& o : open)
        if (o.where.line == line) o.where.endColumn = end + 1;
    }
    pos = eol + 1;
    ++line;
  }
  if (open.empty() || errorPos == std::string_view::npos) return std::nullopt;
  // Only where the line toml++ stopped on starts what no array can hold — a key's assignment
  // or a table header — is the `]` missing; an array that goes on over lines is not.
  std::string_view next =
      text.substr(errorPos, std::min(text.find('\n', errorPos), text.size()) - errorPos);
  const std::size_t first = next.find_first_not_of(" \t");
  if (first == std::string_view::npos) return std::nullopt;
  next.remove_prefix(first);
  const bool header = next.size() > 1 && next[0] == '[' &&
                      (std::isalpha(static_cast<unsigned char>(next[1])) || next[1] == '[');
  std::size_t k = 0;
  while (k < next.size() && (std::isalnum(static_cast<unsigned char>(next[k])) || next[k] == '_' ||
                             next[k] == '-' || next[k] == '.'))
    ++k;
  const std::size_t eq = next.find_first_not_of(" \t", k);
  const bool assignment = k > 0 && !std::isdigit(static_cast<unsigned char>(next[0])) &&
                          eq != std::string_view::npos && next[eq] == '=';
  if (!header && !assignment) return std::nullopt;
  return open.front().where;
}

// Levenshtein distance, case-insensitive, for "did you mean".
std::size_t editDistance(std::string_view a, std::string_view b) {
  auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string_view> closest(std::string_view key,
                                        const std::vector<std::string_view>& known) {
  std::optional<std::string_view> best;
  std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
  for (std::string_view k : known) {
    const std::size_t d = editDistance(key, k);
    if (d < bestDistance) {
      bestDistance = d;
      best = k;
    }
  }
  if (!best) return std::nullopt;
  // Close enough: a third of the longer name, at least one edit; or one name starts the other.
  const std::size_t longer = std::max(key.size(), best->size());
  if (bestDistance <= std::max<std::size_t>(1, longer / 3)) return best;
  for (std::string_view k : known) {
    if (key.size() >= 3 && (k.starts_with(key) || key.starts_with(k))) return k;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Key sets

const std::vector<std::string_view> kTopKeys = {"scene",  "image",  "camera",  "model",
                                                "render", "lights", "objects", "grids"};
const std::vector<std::string_view> kSceneKeys = {"title", "notice", "lecture"};
const std::vector<std::string_view> kImageKeys = {"width", "height", "background"};
const std::vector<std::string_view> kCameraKeys = {"projection", "eye",   "center", "up",
                                                   "fov_y",      "ortho", "near",   "far"};
const std::vector<std::string_view> kModelKeys = {"ambient", "local_viewer", "two_side",
                                                  "color_control"};
const std::vector<std::string_view> kRenderKeys = {"shade", "normalize", "target", "specular_model",
                                                   "attenuation_model"};
const std::vector<std::string_view> kLightKeys = {
    "position",       "space",         "ambient",     "diffuse",     "specular",
    "spot_direction", "spot_exponent", "spot_cutoff", "attenuation", "attenuation_model",
    "spot_model"};
const std::vector<std::string_view> kMaterialKeys = {"ambient", "diffuse", "specular", "emission",
                                                     "shininess"};
const std::vector<std::string_view> kTessellationKeys = {
    "slices", "stacks", "sides", "rings", "inner_radius", "outer_radius", "divisions", "capped"};
const std::vector<std::string_view> kObjectKeys = {
    "mesh",         "slices",        "stacks", "sides",          "rings",     "inner_radius",
    "outer_radius", "divisions",     "capped", "translate",      "rotate",    "scale",
    "material",     "back_material", "lights", "specular_model", "roughness", "refractive_index"};
const std::vector<std::string_view> kGridOwnKeys = {"rows", "columns", "spacing", "center"};
// What may vary along a grid's rows or columns, one entry per row / column.
const std::vector<std::string_view> kGridAxisKeys = {
    "count",  "ambient", "diffuse", "specular",  "emission",       "shininess", "slices",
    "stacks", "sides",   "rings",   "divisions", "specular_model", "roughness", "refractive_index"};

std::vector<std::string_view> gridKeys() {
  std::vector<std::string_view> keys;
  for (std::string_view k : kObjectKeys) {
    if (k != "translate") keys.push_back(k);
  }
  keys.insert(keys.end(), kGridOwnKeys.begin(), kGridOwnKeys.end());
  return keys;
}

std::string_view meshKeysOf(MeshKind kind) {
  switch (kind) {
    case MeshKind::Sphere:
      return "slices, stacks";
    case MeshKind::Torus:
      return "sides, rings, inner_radius, outer_radius";
    case MeshKind::Plane:
    case MeshKind::Cube:
      return "divisions";
    case MeshKind::Cylinder:
      return "slices, stacks, capped";
  }
  return "";
}

// The integer tessellation keys: their range for a kind, or nothing where they do not apply.
std::optional<std::pair<int, int>> tessellationRange(MeshKind kind, std::string_view key) {
  const int hi = kMaxTessellation;
  const bool slicesStacks = kind == MeshKind::Sphere || kind == MeshKind::Cylinder;
  if (key == "slices" && slicesStacks) return std::pair{kMinSlices, hi};
  if (key == "stacks" && slicesStacks) {
    return std::pair{kind == MeshKind::Sphere ? kMinSphereStacks : kMinCylinderStacks, hi};
  }
  if ((key == "sides" || key == "rings") && kind == MeshKind::Torus) {
    return std::pair{kMinSidesRings, hi};
  }
  if (key == "divisions" && (kind == MeshKind::Plane || kind == MeshKind::Cube)) {
    return std::pair{kMinDivisions, hi};
  }
  return std::nullopt;
}

bool applies(MeshKind kind, std::string_view key) {
  if (key == "inner_radius" || key == "outer_radius") return kind == MeshKind::Torus;
  if (key == "capped") return kind == MeshKind::Cylinder;
  return tessellationRange(kind, key).has_value();
}

int* tessellationField(MeshSpec& spec, std::string_view key) {
  if (key == "slices") return &spec.slices;
  if (key == "stacks") return &spec.stacks;
  if (key == "sides") return &spec.sides;
  if (key == "rings") return &spec.rings;
  if (key == "divisions") return &spec.divisions;
  return nullptr;
}

glm::vec4* colourField(Material& m, std::string_view key) {
  if (key == "ambient") return &m.ambient;
  if (key == "diffuse") return &m.diffuse;
  if (key == "specular") return &m.specular;
  if (key == "emission") return &m.emission;
  return nullptr;
}

const char* const kGlRule = kGlRangeRule;  // scene/ranges.h

// ---------------------------------------------------------------------------------------------
// The lecture's models beyond GL (reference/models.h): their names in files and what GL lacks.

const std::initializer_list<std::pair<std::string_view, SpecularModel>> kSpecularModels = {
    {"blinn", SpecularModel::Blinn},
    {"phong", SpecularModel::Phong},
    {"torrance-sparrow", SpecularModel::TorranceSparrow}};
const std::initializer_list<std::pair<std::string_view, AttenuationModel>> kAttenuationModels = {
    {"gl", AttenuationModel::GL},
    {"inverse-square", AttenuationModel::InverseSquare},
    {"clamped", AttenuationModel::Clamped},
    {"observer", AttenuationModel::Observer}};
const std::initializer_list<std::pair<std::string_view, SpotModel>> kSpotModels = {
    {"gl", SpotModel::GL}, {"warn", SpotModel::Warn}};

template <typename E>
std::string modelName(std::initializer_list<std::pair<std::string_view, E>> names, E value) {
  for (const auto& [name, v] : names)
    if (v == value) return std::string(name);
  return "?";
}

// Why GL cannot evaluate a model, and what GL gives instead where it can approximate it.
std::string specularLack(SpecularModel m) {
  switch (m) {
    case SpecularModel::Phong:
      return "the lecture's Phong term cos^n(R, V); GL's specular term is Blinn's (N·H)^n only (" +
             std::string(kGlRule) +
             "); (N·H)^(4n) approximates it when the light is near the viewer";
    case SpecularModel::TorranceSparrow:
      return "the Torrance–Sparrow term (roughness, Fresnel, masking); GL's specular term is "
             "Blinn's (N·H)^n only (" +
             std::string(kGlRule) + "); n ≈ 2/m² − 4 matches its highlight at normal incidence";
    case SpecularModel::Blinn:
      break;
  }
  return "";
}
std::string attenuationLack(AttenuationModel m) {
  switch (m) {
    case AttenuationModel::InverseSquare:
      return "the lecture's 1/d²; GL evaluates only 1/(k0 + k1·d + k2·d²) (eq. 2.4, " +
             std::string(kGlRule) + "), which gives the same with attenuation = [0, 0, 1]";
    case AttenuationModel::Clamped:
      return "the lecture's min(1/(c1 + c2·d + c3·d²), 1); GL's 1/(k0 + k1·d + k2·d²) has no min "
             "(eq. 2.4, " +
             std::string(kGlRule) + "): the same wherever k0 + k1·d + k2·d² ≥ 1";
    case AttenuationModel::Observer:
      return "the lecture's 1/(d0 + d), d0 the distance to the observer; GL has no per-point d0 "
             "(eq. 2.4, " +
             std::string(kGlRule) + "): attenuation = [d0, 1, 0] with a fixed d0 approximates it";
    case AttenuationModel::GL:
      break;
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// The loader: one per file; collects every diagnostic it can.

struct Located {
  const toml::node* node = nullptr;
  std::string path;
};

class Loader {
 public:
  Loader(std::string_view text, std::string file) : file_(std::move(file)) {
    std::size_t start = 0;
    while (start <= text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      lines_.emplace_back(line);
      start = end + 1;
    }
  }

  std::vector<Diagnostic> takeDiagnostics() {
    std::stable_sort(diagnostics_.begin(), diagnostics_.end(),
                     [](const Diagnostic& a, const Diagnostic& b) {
                       return std::pair(a.line, a.column) < std::pair(b.line, b.column);
                     });
    return std::move(diagnostics_);
  }
  bool failed() const { return !diagnostics_.empty(); }

  void error(const toml::source_position& at, std::string path, std::string message) {
    Diagnostic d;
    d.file = file_;
    d.line = static_cast<int>(at.line);
    d.column = static_cast<int>(at.column);
    d.path = std::move(path);
    d.message = std::move(message);
    if (d.line >= 1 && static_cast<std::size_t>(d.line) <= lines_.size()) {
      d.sourceLine = lines_[static_cast<std::size_t>(d.line - 1)];
    }
    diagnostics_.push_back(std::move(d));
  }
  void error(const toml::node& at, std::string path, std::string message) {
    error(at.source().begin, std::move(path), std::move(message));
  }

  void read(const toml::table& root, Scene& scene);

 private:
  // --- generic readers: each reports its own errors and returns whether `out` was set ---

  // Unknown keys are errors, with the nearest known key suggested.
  void checkKeys(const toml::table& table, const std::string& path,
                 const std::vector<std::string_view>& known,
                 std::initializer_list<std::string_view> reportedElsewhere = {}) {
    for (auto&& [key, value] : table) {
      const std::string_view name = key.str();
      if (std::find(known.begin(), known.end(), name) != known.end()) continue;
      if (std::find(reportedElsewhere.begin(), reportedElsewhere.end(), name) !=
          reportedElsewhere.end()) {
        continue;
      }
      std::string message = "unknown key '" + std::string(name) + "'";
      if (const auto suggestion = closest(name, known)) {
        message += " (did you mean '" + std::string(*suggestion) + "'?)";
      } else {
        std::string list;
        for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        message += " (known keys: " + list + ")";
      }
      error(key.source().begin, child(path, name), std::move(message));
    }
  }

  // A table value (a [section] or an inline table); absent: nullptr, no error.
  const toml::table* table(const toml::table& parent, std::string_view key,
                           const std::string& path) {
    const toml::node* node = parent.get(key);
    if (!node) return nullptr;
    if (const toml::table* t = node->as_table()) return t;
    error(*node, child(path, key), "expected a table, got " + typeName(node->type()));
    return nullptr;
  }

  // [[name]]: an array of tables (inline or not).
  std::vector<const toml::table*> tables(const toml::table& parent, std::string_view key) {
    std::vector<const toml::table*> result;
    const toml::node* node = parent.get(key);
    if (!node) return result;
    const toml::array* array = node->as_array();
    if (!array) {
      error(*node, std::string(key),
            "expected an array of tables ([[" + std::string(key) + "]]), got " +
                typeName(node->type()));
      return result;
    }
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& e = *array->get(i);
      if (const toml::table* t = e.as_table()) {
        result.push_back(t);
      } else {
        result.push_back(nullptr);
        error(e, element(std::string(key), i), "expected a table, got " + typeName(e.type()));
      }
    }
    return result;
  }

  // A number (integer or float) as a finite double.
  std::optional<double> toNumber(const toml::node& node, const std::string& path) {
    if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = node.as_floating_point()) {
      const double v = f->get();
      if (std::isnan(v)) {
        error(node, path, "expected a finite number, got nan");
        return std::nullopt;
      }
      if (std::isinf(v)) {
        error(node, path, std::string("expected a finite number, got ") + (v > 0 ? "inf" : "-inf"));
        return std::nullopt;
      }
      return v;
    }
    error(node, path, "expected a number, got " + typeName(node.type()));
    return std::nullopt;
  }

  std::optional<float> toFloat(const toml::node& node, const std::string& path) {
    const auto v = toNumber(node, path);
    if (!v) return std::nullopt;
    if (std::abs(*v) > static_cast<double>(std::numeric_limits<float>::max())) {
      error(node, path, number(*v) + " is outside float's range");
      return std::nullopt;
    }
    return static_cast<float>(*v);
  }

  // A float key; returns the node read (for range messages) or nullptr.
  const toml::node* readFloat(const toml::table& t, std::string_view key, const std::string& path,
                              float& out) {
    const toml::node* node = t.get(key);
    if (!node) return nullptr;
    const auto v = toFloat(*node, child(path, key));
    if (!v) return nullptr;
    out = *v;
    return node;
  }

  std::optional<long long> toInteger(const toml::node& node, const std::string& path) {
    if (const auto* i = node.as_integer()) return i->get();
    error(node, path, "expected an integer, got " + typeName(node.type()));
    return std::nullopt;
  }

  // An integer key in [lo, hi].
  const toml::node* readInt(const toml::table& t, std::string_view key, const std::string& path,
                            long long lo, long long hi, int& out) {
    const toml::node* node = t.get(key);
    if (!node) return nullptr;
    const std::string p = child(path, key);
    const auto v = toInteger(*node, p);
    if (!v) return nullptr;
    if (*v < lo || *v > hi) {
      error(*node, p,
            std::string(key) + " " + std::to_string(*v) + " is outside [" + std::to_string(lo) +
                ", " + std::to_string(hi) + "]");
      return nullptr;
    }
    out = static_cast<int>(*v);
    return node;
  }

  const toml::node* readBool(const toml::table& t, std::string_view key, const std::string& path,
                             bool& out) {
    const toml::node* node = t.get(key);
    if (!node) return nullptr;
    if (const auto* b = node->as_boolean()) {
      out = b->get();
      return node;
    }
    error(*node, child(path, key),
          "expected a boolean (true or false), got " + typeName(node->type()));
    return nullptr;
  }

  const toml::node* readString(const toml::table& t, std::string_view key, const std::string& path,
                               std::string& out) {
    const toml::node* node = t.get(key);
    if (!node) return nullptr;
    if (const auto* s = node->as_string()) {
      out = s->get();
      return node;
    }
    error(*node, child(path, key), "expected a string, got " + typeName(node->type()));
    return nullptr;
  }

  template <typename E>
  const toml::node* readEnum(const toml::table& t, std::string_view key, const std::string& path,
                             std::initializer_list<std::pair<std::string_view, E>> allowed,
                             E& out) {
    std::string s;
    const toml::node* node = readString(t, key, path, s);
    if (!node) return nullptr;
    for (const auto& [name, value] : allowed) {
      if (name == s) {
        out = value;
        return node;
      }
    }
    std::string list;
    for (const auto& [name, value] : allowed) {
      list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    }
    error(*node, child(path, key), "unknown value \"" + s + "\" (allowed: " + list + ")");
    return nullptr;
  }

  // An array of `sizes` numbers (one allowed size, or 3 or 4 for colours).
  std::optional<std::vector<float>> toFloats(const toml::node& node, const std::string& path,
                                             std::initializer_list<std::size_t> sizes,
                                             std::string_view what) {
    const toml::array* array = node.as_array();
    const std::size_t first = *sizes.begin();
    const std::string expected =
        sizes.size() == 1 ? std::to_string(first)
                          : std::to_string(first) + " or " + std::to_string(*(sizes.end() - 1));
    if (!array) {
      error(node, path,
            "expected an array of " + expected + " numbers " + std::string(what) + ", got " +
                typeName(node.type()));
      return std::nullopt;
    }
    if (std::find(sizes.begin(), sizes.end(), array->size()) == sizes.end()) {
      error(node, path,
            "expected " + expected + " numbers " + std::string(what) + ", got " +
                std::to_string(array->size()));
      return std::nullopt;
    }
    std::vector<float> values;
    bool ok = true;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto v = toFloat(*array->get(i), element(path, i));
      ok = ok && v.has_value();
      values.push_back(v.value_or(0.0f));
    }
    if (!ok) return std::nullopt;
    return values;
  }

  template <int N>
  const toml::node* readVec(const toml::table& t, std::string_view key, const std::string& path,
                            std::string_view what, glm::vec<N, float>& out) {
    const toml::node* node = t.get(key);
    if (!node) return nullptr;
    const auto v = toFloats(*node, child(path, key), {static_cast<std::size_t>(N)}, what);
    if (!v) return nullptr;
    for (int i = 0; i < N; ++i) out[i] = (*v)[static_cast<std::size_t>(i)];
    return node;
  }

  std::optional<glm::vec4> toColour(const toml::node& node, const std::string& path) {
    const auto v = toFloats(node, path, {3, 4}, "(r, g, b[, a])");
    if (!v) return std::nullopt;
    return glm::vec4((*v)[0], (*v)[1], (*v)[2], v->size() == 4 ? (*v)[3] : 1.0f);
  }

  const toml::node* readColour(const toml::table& t, std::string_view key, const std::string& path,
                               glm::vec4& out) {
    const toml::node* node = t.get(key);
    if (!node) return nullptr;
    const auto c = toColour(*node, child(path, key));
    if (!c) return nullptr;
    out = *c;
    return node;
  }

  // --- GL's ranges, lifted by target = "reference" ---

  void checkShininess(const toml::node& node, const std::string& path, float v) {
    if (v < 0.0f) {
      error(node, path, "shininess " + number(v) + " is negative (it must be >= 0)");
    } else if (target_ == Target::GL && !glAcceptsShininess(v)) {
      error(node, path,
            "shininess " + number(v) + " is outside GL's range " + kGlShininessRange + " (" +
                kGlRule + ", glMaterial: GL_INVALID_VALUE; target = \"reference\" allows it)");
    }
  }

  // A model GL lacks (`lack` says why; empty: GL has it) needs target = "reference".
  void requireReference(const toml::node& node, const std::string& path, Target target,
                        const std::string& value, const std::string& lack) {
    if (target == Target::GL && !lack.empty()) {
      error(node, path, "\"" + value + "\" is " + lack + " (target = \"reference\" allows it)");
    }
  }

  // roughness > 0, refractive_index > 1 (torrance-sparrow's parameters; docs/models.md).
  void checkSurfaceParameter(const toml::node& node, const std::string& path, std::string_view key,
                             float v) {
    if (key == "roughness" && !(v > 0.0f)) {
      error(node, path, "roughness " + number(v) + " must be > 0 (Beckmann's RMS slope m)");
    } else if (key == "refractive_index" && !(v > 1.0f)) {
      error(node, path,
            "refractive_index " + number(v) + " must be > 1 (Fresnel's η of a dielectric)");
    }
  }

  // --- sections ---
  void readInfo(const toml::table& t, SceneInfo& info);
  void readImage(const toml::table& t, ImageSettings& image);
  void readCamera(const toml::table& t, Camera& camera);
  void readModel(const toml::table& t, LightModel& model);
  void readRender(const toml::table& t, RenderSettings& render);
  void readLight(const toml::table& t, const std::string& path, Light& light);
  void readLightModels(const toml::table& t, const std::string& path, Light& light);
  void readMaterial(const toml::table& t, const std::string& path, Material& material);
  bool readObjectKeys(const toml::table& t, const std::string& path, Object& object);
  void readLightList(const toml::node& node, const std::string& path, Object& object);
  void readGrid(const toml::table& t, const std::string& path, std::vector<Object>& out);

  struct Axis {
    int count = 1;
    // Per entry, what it changes in a cell; keyed by the varying key.
    std::map<std::string, std::vector<std::function<void(Object&)>>, std::less<>> changes;
  };
  bool readAxis(const toml::table& grid, std::string_view key, const std::string& path,
                MeshKind kind, Axis& axis);
  bool addTriangles(const Object& object);

  std::string file_;
  std::vector<std::string> lines_;
  std::vector<Diagnostic> diagnostics_;
  Target target_ = Target::GL;
  RenderSettings render_;  // [render]: the model defaults lights and objects inherit
  std::size_t lightCount_ = 0;
  long long triangles_ = 0;  // drawn so far, over all objects
  bool objectsReported_ = false;
};

void Loader::read(const toml::table& root, Scene& scene) {
  checkKeys(root, "", kTopKeys);
  // [render] first: its target decides which of GL's ranges apply to the rest.
  if (const toml::table* t = table(root, "render", "")) readRender(*t, scene.render);
  target_ = scene.render.target;
  render_ = scene.render;
  if (const toml::table* t = table(root, "scene", "")) readInfo(*t, scene.info);
  if (const toml::table* t = table(root, "image", "")) readImage(*t, scene.image);
  if (const toml::table* t = table(root, "camera", "")) readCamera(*t, scene.camera);
  if (const toml::table* t = table(root, "model", "")) readModel(*t, scene.model);

  const auto lights = tables(root, "lights");
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const std::string path = element("lights", i);
    if (i == static_cast<std::size_t>(kMaxLights)) {
      const toml::node& at = *root.get("lights")->as_array()->get(i);
      error(at, path,
            "more than 8 lights (GL_LIGHT0 to GL_LIGHT7; the scene has " +
                std::to_string(lights.size()) + ")");
    }
    if (i >= static_cast<std::size_t>(kMaxLights)) continue;
    Light light = defaultLight(static_cast<int>(i));
    if (lights[i]) readLight(*lights[i], path, light);
    scene.lights.push_back(light);
  }
  lightCount_ = scene.lights.size();

  const auto objects = tables(root, "objects");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (!objects[i]) continue;
    const std::string path = element("objects", i);
    Object object;
    checkKeys(*objects[i], path, kObjectKeys);
    if (!readObjectKeys(*objects[i], path, object)) continue;
    readVec<3>(*objects[i], "translate", path, "(x, y, z)", object.translate);
    if (scene.objects.size() >= static_cast<std::size_t>(kMaxObjects)) {
      if (!objectsReported_) {
        error(*objects[i], path, "more than " + std::to_string(kMaxObjects) + " objects");
        objectsReported_ = true;
      }
      continue;
    }
    if (addTriangles(object)) {
      error(*objects[i], path,
            "this " + std::string(meshKindName(object.mesh.kind)) + " brings the scene to " +
                std::to_string(triangles_) + " triangles, over the limit of " +
                std::to_string(kMaxSceneTriangles));
    }
    scene.objects.push_back(std::move(object));
  }
  // Grids expand after the [[objects]], in order.
  const auto grids = tables(root, "grids");
  for (std::size_t i = 0; i < grids.size(); ++i) {
    if (grids[i]) readGrid(*grids[i], element("grids", i), scene.objects);
  }
}

// Counts the object's triangles; true when it is the one that passes the scene's limit.
bool Loader::addTriangles(const Object& object) {
  const long long before = triangles_;
  triangles_ += static_cast<long long>(triangleCount(object.mesh));
  return before <= kMaxSceneTriangles && triangles_ > kMaxSceneTriangles;
}

void Loader::readInfo(const toml::table& t, SceneInfo& info) {
  checkKeys(t, "scene", kSceneKeys);
  readString(t, "title", "scene", info.title);
  readString(t, "notice", "scene", info.notice);
  readString(t, "lecture", "scene", info.lecture);
}

void Loader::readImage(const toml::table& t, ImageSettings& image) {
  checkKeys(t, "image", kImageKeys);
  const toml::node* w = readInt(t, "width", "image", 1, kMaxImageSide, image.width);
  const toml::node* h = readInt(t, "height", "image", 1, kMaxImageSide, image.height);
  const long long pixels = static_cast<long long>(image.width) * image.height;
  if ((w || h) && pixels > kMaxImagePixels) {
    error(h ? *h : *w, h ? "image.height" : "image.width",
          "image of " + std::to_string(image.width) + " x " + std::to_string(image.height) + " = " +
              std::to_string(pixels) + " pixels is over the limit of " +
              std::to_string(kMaxImagePixels) + " (64 Mpixels)");
  }
  if (const toml::node* node = readColour(t, "background", "image", image.background)) {
    // glClearColor clamps to [0, 1] (§4.2.3): a value outside would not be what GL clears to.
    for (int i = 0; i < 4; ++i) {
      const float v = image.background[i];
      if (v < 0.0f || v > 1.0f) {
        const toml::node& e = *node->as_array()->get(static_cast<std::size_t>(i));
        error(e, element("image.background", static_cast<std::size_t>(i)),
              "background component " + number(v) + " is outside [0, 1] (glClearColor clamps)");
      }
    }
  }
}

void Loader::readCamera(const toml::table& t, Camera& camera) {
  const std::string path = "camera";
  checkKeys(t, path, kCameraKeys);
  readEnum<Projection>(t, "projection", path,
                       {{"perspective", Projection::Perspective}, {"ortho", Projection::Ortho}},
                       camera.projection);
  const toml::node* eye = readVec<3>(t, "eye", path, "(x, y, z)", camera.eye);
  const toml::node* center = readVec<3>(t, "center", path, "(x, y, z)", camera.center);
  const toml::node* up = readVec<3>(t, "up", path, "(x, y, z)", camera.up);
  const bool eyeOk = eye || !t.get("eye");
  const bool centerOk = center || !t.get("center");
  const bool upOk = up || !t.get("up");
  if (eyeOk && centerOk) {
    if (camera.eye == camera.center) {
      const toml::node& at = center ? *center : eye ? *eye : static_cast<const toml::node&>(t);
      error(at,
            center ? "camera.center"
            : eye  ? "camera.eye"
                   : "camera",
            "eye and center are the same point " + tuple(camera.eye) +
                ": the view direction is undefined");
    } else if (upOk) {
      // as gluLookAt / glm::lookAt compute it, in float
      const glm::vec3 forward = glm::normalize(camera.center - camera.eye);
      if (camera.up == glm::vec3(0.0f)) {
        error(up ? *up : static_cast<const toml::node&>(t), "camera.up", "up has zero length");
      } else if (glm::cross(forward, camera.up) == glm::vec3(0.0f)) {
        error(up ? *up : static_cast<const toml::node&>(t), "camera.up",
              "up " + tuple(camera.up) + " is parallel to the view direction " +
                  tuple(camera.center - camera.eye));
      }
    }
  } else if (up && camera.up == glm::vec3(0.0f)) {
    error(*up, "camera.up", "up has zero length");
  }
  if (const toml::node* node = readFloat(t, "fov_y", path, camera.fovY)) {
    if (!(camera.fovY > 0.0f && camera.fovY < 180.0f)) {
      error(*node, "camera.fov_y", "fov_y " + number(camera.fovY) + " is outside (0, 180) degrees");
    }
  }
  if (const toml::node* node =
          readVec<4>(t, "ortho", path, "(left, right, bottom, top)", camera.ortho)) {
    const glm::vec4& o = camera.ortho;
    if (!(o[0] < o[1])) {
      error(*node, "camera.ortho",
            "left " + number(o[0]) + " must be less than right " + number(o[1]));
    } else if (!(o[2] < o[3])) {
      error(*node, "camera.ortho",
            "bottom " + number(o[2]) + " must be less than top " + number(o[3]));
    }
  }
  const toml::node* nearNode = readFloat(t, "near", path, camera.zNear);
  const bool nearOk = nearNode || !t.get("near");
  if (nearNode && camera.projection == Projection::Perspective && !(camera.zNear > 0.0f)) {
    error(*nearNode, "camera.near",
          "near " + number(camera.zNear) + " must be > 0 for a perspective projection");
  }
  const toml::node* farNode = readFloat(t, "far", path, camera.zFar);
  if (nearOk && (farNode || nearNode) && !(camera.zFar > camera.zNear)) {
    error(farNode ? *farNode : *nearNode, farNode ? "camera.far" : "camera.near",
          "far " + number(camera.zFar) + " must be greater than near " + number(camera.zNear));
  }
}

void Loader::readModel(const toml::table& t, LightModel& model) {
  checkKeys(t, "model", kModelKeys);
  readColour(t, "ambient", "model", model.ambient);
  readBool(t, "local_viewer", "model", model.localViewer);
  readBool(t, "two_side", "model", model.twoSide);
  readEnum<ColorControl>(
      t, "color_control", "model",
      {{"single", ColorControl::Single}, {"separate_specular", ColorControl::SeparateSpecular}},
      model.colorControl);
}

void Loader::readRender(const toml::table& t, RenderSettings& render) {
  checkKeys(t, "render", kRenderKeys);
  readEnum<Shade>(t, "shade", "render",
                  {{"flat", Shade::Flat}, {"smooth", Shade::Smooth}, {"phong", Shade::Phong}},
                  render.shade);
  readEnum<NormalMode>(t, "normalize", "render",
                       {{"none", NormalMode::None},
                        {"rescale", NormalMode::Rescale},
                        {"normalize", NormalMode::Normalize}},
                       render.normalize);
  readEnum<Target>(t, "target", "render", {{"gl", Target::GL}, {"reference", Target::Reference}},
                   render.target);
  // The scene-wide model defaults; a value GL lacks needs target = "reference".
  if (const toml::node* node = readEnum<SpecularModel>(t, "specular_model", "render",
                                                       kSpecularModels, render.specularModel)) {
    requireReference(*node, "render.specular_model", render.target,
                     modelName(kSpecularModels, render.specularModel),
                     specularLack(render.specularModel));
  }
  if (const toml::node* node = readEnum<AttenuationModel>(
          t, "attenuation_model", "render", kAttenuationModels, render.attenuationModel)) {
    requireReference(*node, "render.attenuation_model", render.target,
                     modelName(kAttenuationModels, render.attenuationModel),
                     attenuationLack(render.attenuationModel));
  }
}

void Loader::readLight(const toml::table& t, const std::string& path, Light& light) {
  checkKeys(t, path, kLightKeys);
  readVec<4>(t, "position", path, "(x, y, z, w; w = 0: directional)", light.position);
  readEnum<LightSpace>(t, "space", path, {{"eye", LightSpace::Eye}, {"world", LightSpace::World}},
                       light.space);
  readColour(t, "ambient", path, light.ambient);
  readColour(t, "diffuse", path, light.diffuse);
  readColour(t, "specular", path, light.specular);
  if (const toml::node* node =
          readVec<3>(t, "spot_direction", path, "(x, y, z)", light.spotDirection)) {
    if (light.spotDirection == glm::vec3(0.0f)) {
      error(*node, child(path, "spot_direction"), "spot_direction has zero length");
    }
  }
  if (const toml::node* node = readFloat(t, "spot_exponent", path, light.spotExponent)) {
    const float v = light.spotExponent;
    if (v < 0.0f) {
      error(*node, child(path, "spot_exponent"),
            "spot_exponent " + number(v) + " is negative (it must be >= 0)");
    } else if (target_ == Target::GL && !glAcceptsSpotExponent(v)) {
      error(*node, child(path, "spot_exponent"),
            "spot_exponent " + number(v) + " is outside GL's range " + kGlSpotExponentRange + " (" +
                kGlRule + ", glLight: GL_INVALID_VALUE; target = \"reference\" allows it)");
    }
  }
  if (const toml::node* node = readFloat(t, "spot_cutoff", path, light.spotCutoff)) {
    const float v = light.spotCutoff;
    const std::string p = child(path, "spot_cutoff");
    if (target_ == Target::GL && !glAcceptsSpotCutoff(v)) {
      error(*node, p,
            "spot_cutoff " + number(v) + " is outside GL's range " + kGlSpotCutoffRange + " (" +
                kGlRule + ", glLight: GL_INVALID_VALUE; target = \"reference\" allows up to 180)");
    } else if (!(v >= 0.0f && v <= kReferenceMaxSpotCutoff)) {
      error(*node, p, "spot_cutoff " + number(v) + " is outside [0, 180] degrees");
    }
  }
  if (const toml::node* node =
          readVec<3>(t, "attenuation", path, "(constant, linear, quadratic)", light.attenuation)) {
    bool negative = false;
    for (int i = 0; i < 3; ++i) {
      if (!glAcceptsAttenuation(light.attenuation[i])) {
        negative = true;
        error(*node->as_array()->get(static_cast<std::size_t>(i)),
              element(child(path, "attenuation"), static_cast<std::size_t>(i)),
              "attenuation factor " + number(light.attenuation[i]) + " is negative (" + kGlRule +
                  ", glLight: GL_INVALID_VALUE)");
      }
    }
    if (!negative && light.attenuation == glm::vec3(0.0f) && !light.isDirectional()) {
      error(*node, child(path, "attenuation"),
            "attenuation (0, 0, 0) divides by zero for a positional light");
    }
  }
  readLightModels(t, path, light);
}

// attenuation_model and spot_model (reference/models.h), once the light's other keys are read.
void Loader::readLightModels(const toml::table& t, const std::string& path, Light& light) {
  AttenuationModel model = AttenuationModel::GL;
  if (const toml::node* node =
          readEnum<AttenuationModel>(t, "attenuation_model", path, kAttenuationModels, model)) {
    const std::string p = child(path, "attenuation_model");
    const std::string name = modelName(kAttenuationModels, model);
    if (light.isDirectional() && model != AttenuationModel::GL) {
      error(*node, p,
            "attenuation_model \"" + name +
                "\" needs a positional light (w != 0): a directional light has no distance (its "
                "attenuation is 1, " +
                kGlRule + ")");
    } else {
      light.attenuationModel = model;
      requireReference(*node, p, target_, name, attenuationLack(model));
    }
  }
  const AttenuationModel resolved = light.isDirectional()
                                        ? AttenuationModel::GL
                                        : light.attenuationModel.value_or(render_.attenuationModel);
  if (const toml::node* node = t.get("attenuation");
      node &&
      (resolved == AttenuationModel::InverseSquare || resolved == AttenuationModel::Observer)) {
    error(*node, child(path, "attenuation"),
          "the coefficients are not used by attenuation_model \"" +
              modelName(kAttenuationModels, resolved) + "\"" +
              (light.attenuationModel ? "" : " (from [render])") +
              (resolved == AttenuationModel::InverseSquare ? " (1/d²)" : " (1/(d0 + d))"));
  }
  if (const toml::node* node =
          readEnum<SpotModel>(t, "spot_model", path, kSpotModels, light.spotModel)) {
    // Warn's factor is GL's spot factor (docs/models.md), but for a cutoff of 180, where GL
    // ignores the exponent.
    if (light.spotModel == SpotModel::Warn && target_ == Target::GL &&
        light.spotCutoff == kGlNoSpotCutoff && light.spotExponent != 0.0f) {
      error(*node, child(path, "spot_model"),
            "\"warn\" with spot_cutoff 180: Warn's cos^c fall-off covers the half-space in front "
            "of the source, but GL ignores spot_exponent when spot_cutoff is 180 (" +
                std::string(kGlRule) +
                "); spot_cutoff = 90 gives GL the same factor (target = \"reference\" allows it)");
    }
  }
}

void Loader::readMaterial(const toml::table& t, const std::string& path, Material& material) {
  checkKeys(t, path, kMaterialKeys);
  readColour(t, "ambient", path, material.ambient);
  readColour(t, "diffuse", path, material.diffuse);
  readColour(t, "specular", path, material.specular);
  readColour(t, "emission", path, material.emission);
  if (const toml::node* node = readFloat(t, "shininess", path, material.shininess)) {
    checkShininess(*node, child(path, "shininess"), material.shininess);
  }
}

void Loader::readLightList(const toml::node& node, const std::string& path, Object& object) {
  const toml::array* array = node.as_array();
  if (!array) {
    error(node, path, "expected an array of light indices, got " + typeName(node.type()));
    return;
  }
  std::vector<int> indices;
  bool ok = true;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& e = *array->get(i);
    const std::string p = element(path, i);
    const auto v = toInteger(e, p);
    if (!v) {
      ok = false;
      continue;
    }
    if (*v < 0 || static_cast<unsigned long long>(*v) >= lightCount_) {
      ok = false;
      error(e, p,
            "light " + std::to_string(*v) + " does not exist (" +
                (lightCount_ == 0 ? std::string("the scene has no lights")
                                  : "the scene has " + std::to_string(lightCount_) +
                                        " lights: 0 to " + std::to_string(lightCount_ - 1)) +
                ")");
      continue;
    }
    if (std::find(indices.begin(), indices.end(), static_cast<int>(*v)) != indices.end()) {
      ok = false;
      error(e, p, "light " + std::to_string(*v) + " is listed twice");
      continue;
    }
    indices.push_back(static_cast<int>(*v));
  }
  if (ok) {
    std::sort(indices.begin(), indices.end());
    object.lights = std::move(indices);
  }
}

// Every object key but translate (grids place their cells themselves). Unknown keys are the
// caller's to check. False when the mesh kind itself is wrong (nothing else can be checked).
bool Loader::readObjectKeys(const toml::table& t, const std::string& path, Object& object) {
  MeshSpec& mesh = object.mesh;
  if (t.get("mesh") && !readEnum<MeshKind>(t, "mesh", path,
                                           {{"sphere", MeshKind::Sphere},
                                            {"torus", MeshKind::Torus},
                                            {"plane", MeshKind::Plane},
                                            {"cube", MeshKind::Cube},
                                            {"cylinder", MeshKind::Cylinder}},
                                           mesh.kind)) {
    return false;
  }
  for (auto&& [key, value] : t) {
    const std::string_view name = key.str();
    if (std::find(kTessellationKeys.begin(), kTessellationKeys.end(), name) ==
        kTessellationKeys.end()) {
      continue;
    }
    if (!applies(mesh.kind, name)) {
      error(key.source().begin, child(path, name),
            "'" + std::string(name) + "' does not apply to a " +
                std::string(meshKindName(mesh.kind)) +
                " (its keys: " + std::string(meshKeysOf(mesh.kind)) + ")");
      continue;
    }
    if (int* field = tessellationField(mesh, name)) {
      const auto range = tessellationRange(mesh.kind, name);
      readInt(t, name, path, range->first, range->second, *field);
    }
  }
  for (std::string_view radius : {"inner_radius", "outer_radius"}) {
    if (!applies(mesh.kind, radius)) continue;
    float& field = radius == "inner_radius" ? mesh.innerRadius : mesh.outerRadius;
    if (const toml::node* node = readFloat(t, radius, path, field)) {
      if (!(field > 0.0f)) {
        error(*node, child(path, radius),
              std::string(radius) + " " + number(field) + " must be > 0");
      }
    }
  }
  if (applies(mesh.kind, "capped")) readBool(t, "capped", path, mesh.capped);

  if (const toml::node* node = t.get("rotate")) {
    glm::vec4 r;
    if (readVec<4>(t, "rotate", path, "(angle in degrees, axis x, y, z)", r)) {
      const glm::vec3 axis(r[1], r[2], r[3]);
      if (axis == glm::vec3(0.0f)) {
        error(*node, child(path, "rotate"), "the rotation axis (0, 0, 0) has zero length");
      } else {
        object.rotate = Rotation{r[0], axis};
      }
    }
  }
  if (const toml::node* node = t.get("scale")) {
    const std::string p = child(path, "scale");
    bool ok = false;
    if (node->is_number()) {  // a number is a uniform scale
      if (const auto s = toFloat(*node, p)) {
        object.scale = glm::vec3(*s);
        ok = true;
      }
    } else {
      ok = readVec<3>(t, "scale", path, "(x, y, z) or a single number", object.scale) != nullptr;
    }
    if (ok && (object.scale.x == 0.0f || object.scale.y == 0.0f || object.scale.z == 0.0f)) {
      error(*node, p,
            "scale " + tuple(object.scale) +
                " has a zero component: the normal matrix (its inverse transpose) does not exist");
    }
  }
  if (const toml::table* m = table(t, "material", path)) {
    readMaterial(*m, child(path, "material"), object.front);
  }
  if (const toml::table* m = table(t, "back_material", path)) {
    Material back;
    readMaterial(*m, child(path, "back_material"), back);
    object.back = back;
  }
  if (const toml::node* node = t.get("lights")) readLightList(*node, child(path, "lights"), object);
  SpecularModel model = SpecularModel::Blinn;
  if (const toml::node* node =
          readEnum<SpecularModel>(t, "specular_model", path, kSpecularModels, model)) {
    object.specularModel = model;
    requireReference(*node, child(path, "specular_model"), target_,
                     modelName(kSpecularModels, model), specularLack(model));
  }
  if (const toml::node* node = readFloat(t, "roughness", path, object.roughness)) {
    checkSurfaceParameter(*node, child(path, "roughness"), "roughness", object.roughness);
  }
  if (const toml::node* node = readFloat(t, "refractive_index", path, object.refractiveIndex)) {
    checkSurfaceParameter(*node, child(path, "refractive_index"), "refractive_index",
                          object.refractiveIndex);
  }
  return true;
}

// rows / columns: a count, or a table of per-row / per-column values (with an optional count).
bool Loader::readAxis(const toml::table& grid, std::string_view key, const std::string& gridPath,
                      MeshKind kind, Axis& axis) {
  const toml::node* node = grid.get(key);
  if (!node) return true;
  const std::string path = child(gridPath, key);
  const std::string noun = key == "rows" ? "rows" : "columns";
  const std::string one = key == "rows" ? "row" : "column";
  if (node->is_integer()) {
    return readInt(grid, key, gridPath, 1, kMaxGridSide, axis.count) != nullptr;
  }
  const toml::table* t = node->as_table();
  if (!t) {
    error(*node, path,
          "expected an integer (the number of " + noun + ") or a table of per-" + one +
              " values, got " + typeName(node->type()));
    return false;
  }
  checkKeys(*t, path, kGridAxisKeys);
  bool ok = true;
  const toml::node* countNode = nullptr;
  if (t->get("count")) {
    countNode = readInt(*t, "count", path, 1, kMaxGridSide, axis.count);
    ok = countNode != nullptr;
  }
  // The first list fixes the count when none is given; the others must agree.
  std::optional<std::pair<std::string, std::size_t>> first;
  for (auto&& [k, value] : *t) {
    const std::string_view name = k.str();
    if (name == "count") continue;
    if (std::find(kGridAxisKeys.begin(), kGridAxisKeys.end(), name) == kGridAxisKeys.end()) {
      continue;  // reported by checkKeys
    }
    const std::string p = child(path, name);
    const bool tessellation = name != "ambient" && name != "diffuse" && name != "specular" &&
                              name != "emission" && name != "shininess" &&
                              name != "specular_model" && name != "roughness" &&
                              name != "refractive_index";
    if (tessellation && !applies(kind, name)) {
      ok = false;
      error(k.source().begin, p,
            "'" + std::string(name) + "' does not apply to a " + std::string(meshKindName(kind)) +
                " (its keys: " + std::string(meshKeysOf(kind)) + ")");
      continue;
    }
    const toml::array* list = value.as_array();
    if (!list) {
      ok = false;
      error(value, p,
            "expected an array with one entry per " + one + ", got " + typeName(value.type()));
      continue;
    }
    const std::size_t size = list->size();
    if (countNode && size != static_cast<std::size_t>(axis.count)) {
      ok = false;
      error(value, p,
            std::string(name) + " has " + std::to_string(size) + " entries but the grid has " +
                std::to_string(axis.count) + " " + noun);
      continue;
    }
    if (!countNode) {
      if (!first) {
        first = std::pair{std::string(name), size};
        if (size < 1 || size > static_cast<std::size_t>(kMaxGridSide)) {
          ok = false;
          error(value, p,
                std::string(name) + " has " + std::to_string(size) + " entries: a grid has 1 to " +
                    std::to_string(kMaxGridSide) + " " + noun);
          continue;
        }
        axis.count = static_cast<int>(size);
      } else if (size != first->second) {
        ok = false;
        error(value, p,
              std::string(name) + " has " + std::to_string(size) + " entries but " + first->first +
                  " has " + std::to_string(first->second) + " (one per " + one + ")");
        continue;
      }
    }
    std::vector<std::function<void(Object&)>> changes;
    for (std::size_t i = 0; i < size; ++i) {
      const toml::node& e = *list->get(i);
      const std::string ep = element(p, i);
      if (tessellation) {
        const auto range = tessellationRange(kind, name);
        const auto v = toInteger(e, ep);
        if (!v) {
          ok = false;
          continue;
        }
        if (*v < range->first || *v > range->second) {
          ok = false;
          error(e, ep,
                std::string(name) + " " + std::to_string(*v) + " is outside [" +
                    std::to_string(range->first) + ", " + std::to_string(range->second) + "]");
          continue;
        }
        changes.push_back([field = std::string(name), v = static_cast<int>(*v)](Object& o) {
          *tessellationField(o.mesh, field) = v;
        });
      } else if (name == "shininess") {
        const auto v = toFloat(e, ep);
        if (!v) {
          ok = false;
          continue;
        }
        checkShininess(e, ep, *v);
        changes.push_back([v = *v](Object& o) { o.front.shininess = v; });
      } else if (name == "roughness" || name == "refractive_index") {
        const auto v = toFloat(e, ep);
        if (!v) {
          ok = false;
          continue;
        }
        checkSurfaceParameter(e, ep, name, *v);
        if (name == "roughness")
          changes.push_back([v = *v](Object& o) { o.roughness = v; });
        else
          changes.push_back([v = *v](Object& o) { o.refractiveIndex = v; });
      } else if (name == "specular_model") {
        const auto* text = e.as_string();
        std::optional<SpecularModel> model;
        if (!text) {
          error(e, ep, "expected a string, got " + typeName(e.type()));
        } else {
          for (const auto& [n, m] : kSpecularModels)
            if (n == text->get()) model = m;
          if (!model) {
            error(e, ep,
                  "unknown value \"" + text->get() +
                      "\" (allowed: \"blinn\", \"phong\", \"torrance-sparrow\")");
          } else {
            requireReference(e, ep, target_, text->get(), specularLack(*model));
          }
        }
        if (!model) {
          ok = false;
          continue;
        }
        changes.push_back([m = *model](Object& o) { o.specularModel = m; });
      } else {
        std::optional<glm::vec4> c;
        if (e.is_number()) {  // a number v is the grey (v, v, v, 1)
          if (const auto v = toFloat(e, ep)) c = glm::vec4(*v, *v, *v, 1.0f);
        } else if (!e.is_array()) {
          error(e, ep,
                "expected a number (a grey) or an array of 3 or 4 numbers (r, g, b[, a]), got " +
                    typeName(e.type()));
        } else {
          c = toColour(e, ep);
        }
        if (!c) {
          ok = false;
          continue;
        }
        changes.push_back(
            [field = std::string(name), c = *c](Object& o) { *colourField(o.front, field) = c; });
      }
    }
    axis.changes.emplace(std::string(name), std::move(changes));
  }
  return ok;
}

void Loader::readGrid(const toml::table& t, const std::string& path, std::vector<Object>& out) {
  static const std::vector<std::string_view> known = gridKeys();
  for (auto&& [key, value] : t) {
    if (key.str() == "translate") {
      error(key.source().begin, child(path, "translate"),
            "'translate' does not apply to a grid (its cells are placed by center and spacing)");
    }
  }
  checkKeys(t, path, known, {"translate"});

  Object base;
  if (!readObjectKeys(t, path, base)) return;
  glm::vec2 spacing(2.5f, 2.5f);
  glm::vec3 center(0.0f);
  readVec<2>(t, "spacing", path, "(x, y)", spacing);
  readVec<3>(t, "center", path, "(x, y, z)", center);
  Axis rows, columns;
  bool ok = readAxis(t, "rows", path, base.mesh.kind, rows);
  ok = readAxis(t, "columns", path, base.mesh.kind, columns) && ok;
  for (const auto& [key, changes] : rows.changes) {
    if (columns.changes.contains(key)) {
      ok = false;
      const toml::node* node = t.get("rows")->as_table()->get(key);
      error(*node, child(child(path, "rows"), key),
            "'" + key + "' varies both across the columns and down the rows");
    }
  }
  if (!ok || failed()) return;  // nothing to expand that could be trusted
  const long long cells = static_cast<long long>(rows.count) * columns.count;
  if (static_cast<long long>(out.size()) + cells > kMaxObjects) {
    if (!objectsReported_) {
      error(t, path,
            "this grid's " + std::to_string(cells) + " cells take the scene over " +
                std::to_string(kMaxObjects) + " objects");
      objectsReported_ = true;
    }
    return;
  }
  bool overLimit = false;  // this grid passes the triangle limit
  for (int r = 0; r < rows.count; ++r) {
    for (int c = 0; c < columns.count; ++c) {
      Object cell = base;
      // row 0 at the top: y decreases down the rows; the grid is centred on `center`
      cell.translate = center + glm::vec3((c - (columns.count - 1) * 0.5f) * spacing.x,
                                          ((rows.count - 1) * 0.5f - r) * spacing.y, 0.0f);
      for (const auto& [key, changes] : columns.changes) changes[static_cast<std::size_t>(c)](cell);
      for (const auto& [key, changes] : rows.changes) changes[static_cast<std::size_t>(r)](cell);
      if (addTriangles(cell)) overLimit = true;
      out.push_back(std::move(cell));
    }
  }
  if (overLimit) {
    error(t, path,
          "this grid of " + std::to_string(cells) + " cells brings the scene to " +
              std::to_string(triangles_) + " triangles, over the limit of " +
              std::to_string(kMaxSceneTriangles));
  }
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::string Diagnostic::format() const {
  std::string s = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: ";
  if (!path.empty()) s += path + ": ";
  s += message;
  if (line < 1) return s;
  s += "\n  " + sourceLine + "\n  ";
  // The caret under column `column` (codepoints, as toml++ counts them); tabs kept for alignment.
  int count = 1;
  for (std::size_t i = 0; i < sourceLine.size() && count < column; ++i) {
    const auto byte = static_cast<unsigned char>(sourceLine[i]);
    if ((byte & 0xC0) == 0x80) continue;  // a UTF-8 continuation byte: same codepoint
    s += byte == '\t' ? '\t' : ' ';
    ++count;
  }
  for (; count < column; ++count) s += ' ';
  return s + "^";
}

LoadResult parseScene(std::string_view text, const std::string& fileName) {
  LoadResult result;
  Loader loader(text, fileName);
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(fileName));
  } catch (const toml::parse_error& e) {
    std::string message(e.description());
    // A grid form once proposed (rows = N beside [grids.rows]) is not valid TOML: say what is.
    for (std::string_view axis : {"rows", "columns"}) {
      if (message.find("existing integer 'grids." + std::string(axis) + "' as table") !=
          std::string::npos) {
        message += " (a grid's " + std::string(axis) + " is a count or a table, not both: put " +
                   "count = N inside [grids." + std::string(axis) + "])";
      }
    }
    // A `[` left open on an earlier line: say so where the `]` is missing, with the key path.
    if (const auto u = unclosedBracket(text, e.source().begin.line)) {
      toml::source_position at{static_cast<toml::source_index>(u->line),
                               static_cast<toml::source_index>(u->endColumn)};
      message = u->header ? "missing ']' closing the table header '[" + u->path + "'"
                          : "missing ']': the array opened at " + std::to_string(u->line) + ":" +
                                std::to_string(u->column) + " is not closed (toml++ stopped at " +
                                std::to_string(e.source().begin.line) + ":" +
                                std::to_string(e.source().begin.column) + ": " + message + ")";
      loader.error(at, u->header ? "" : u->path, std::move(message));
    } else {
      loader.error(e.source().begin, "", std::move(message));
    }
    result.diagnostics = loader.takeDiagnostics();
    return result;
  }
  Scene scene;
  scene.name = std::filesystem::path(fileName).stem().string();
  scene.sourcePath = fileName;
  loader.read(root, scene);
  result.diagnostics = loader.takeDiagnostics();
  if (result.diagnostics.empty()) result.scene = std::move(scene);
  return result;
}

LoadResult loadScene(const std::string& path, std::string* source) {
  auto unreadable = [&](std::string message) {
    LoadResult result;
    Diagnostic d;
    d.file = path;
    d.message = std::move(message);
    result.diagnostics.push_back(std::move(d));
    return result;
  };
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    return unreadable("cannot read the file: " + (ec ? ec.message() : "it does not exist"));
  }
  if (std::filesystem::is_directory(status)) return unreadable("cannot read the file: a directory");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    return unreadable("the file is " + std::to_string(size) + " bytes, over the limit of " +
                      std::to_string(kMaxFileBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return unreadable("cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return unreadable("cannot read the file");
  std::string content = text.str();
  LoadResult result = parseScene(content, path);
  if (source) *source = std::move(content);
  return result;
}

std::vector<std::string> glRefusals(const Scene& scene) {
  std::vector<std::string> refusals;
  const std::string rule = std::string(" (") + kGlRule;
  if (scene.lights.size() > static_cast<std::size_t>(kMaxLights)) {
    refusals.push_back("the scene has " + std::to_string(scene.lights.size()) +
                       " lights, more than GL_MAX_LIGHTS = 8" + rule + ")");
  }
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    const std::string path = element("lights", i);
    if (!glAcceptsSpotExponent(l.spotExponent)) {
      refusals.push_back(path + ".spot_exponent = " + number(l.spotExponent) +
                         " is outside GL's range " + kGlSpotExponentRange + rule +
                         ", glLight: GL_INVALID_VALUE)");
    }
    if (!glAcceptsSpotCutoff(l.spotCutoff)) {
      refusals.push_back(path + ".spot_cutoff = " + number(l.spotCutoff) +
                         " is outside GL's range " + kGlSpotCutoffRange + rule +
                         ", glLight: GL_INVALID_VALUE)");
    }
    for (int k = 0; k < 3; ++k) {
      if (!glAcceptsAttenuation(l.attenuation[k])) {
        refusals.push_back(element(path + ".attenuation", static_cast<std::size_t>(k)) + " = " +
                           number(l.attenuation[k]) + " is negative" + rule +
                           ", glLight: GL_INVALID_VALUE)");
      }
    }
    // The lecture's models GL lacks (reference/models.h).
    if (const AttenuationModel m = scene.attenuationModelOf(i); m != AttenuationModel::GL) {
      refusals.push_back(path + ".attenuation_model = \"" + modelName(kAttenuationModels, m) +
                         "\"" + (l.attenuationModel ? "" : " (from [render])") + " is " +
                         attenuationLack(m));
    }
    if (l.spotModel == SpotModel::Warn && l.spotCutoff == kGlNoSpotCutoff &&
        l.spotExponent != 0.0f) {
      refusals.push_back(
          path + ".spot_model = \"warn\" with spot_cutoff = 180 and spot_exponent = " +
          number(l.spotExponent) + ": GL ignores the exponent when the cutoff is 180" + rule +
          "); spot_cutoff = 90 gives GL the same factor");
    }
  }
  auto material = [&](const Material& m, const std::string& path) {
    if (!glAcceptsShininess(m.shininess)) {
      refusals.push_back(path + ".shininess = " + number(m.shininess) + " is outside GL's range " +
                         kGlShininessRange + rule + ", glMaterial: GL_INVALID_VALUE)");
    }
  };
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string path = element("objects", i);
    material(scene.objects[i].front, path + ".material");
    if (scene.objects[i].back) material(*scene.objects[i].back, path + ".back_material");
    if (const SpecularModel m = scene.specularModelOf(i); m != SpecularModel::Blinn) {
      refusals.push_back(path + ".specular_model = \"" + modelName(kSpecularModels, m) + "\"" +
                         (scene.objects[i].specularModel ? "" : " (from [render])") + " is " +
                         specularLack(m));
    }
  }
  return refusals;
}

std::optional<std::string_view> closestName(std::string_view name,
                                            const std::vector<std::string_view>& known) {
  return closest(name, known);
}

}  // namespace lightlab::scene
