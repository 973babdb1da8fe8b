#include "window/listing_model.h"

#include "scene/ranges.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <variant>

namespace lightlab::window {
namespace {

const gl::EnumArg* enumArg(const gl::Call& call, std::size_t i) {
  return i < call.args.size() ? std::get_if<gl::EnumArg>(&call.args[i]) : nullptr;
}

std::string enumName(const gl::Call& call, std::size_t i) {
  const gl::EnumArg* e = enumArg(call, i);
  return e ? e->name : std::string();
}

// GL_LIGHT3 -> 3; -1 when not a light.
int lightIndex(const std::string& name) {
  if (name.rfind("GL_LIGHT", 0) != 0 || name.size() != 9 || !std::isdigit(name[8])) return -1;
  return name[8] - '0';
}

// The numeric values of a call's arguments, in order (enums and data blocks have none).
std::vector<float> numbers(const gl::Call& call) {
  std::vector<float> v;
  for (const gl::Arg& a : call.args) {
    if (const auto* i = std::get_if<std::int64_t>(&a)) v.push_back(float(*i));
    if (const auto* d = std::get_if<double>(&a)) v.push_back(float(*d));
    if (const auto* f = std::get_if<std::vector<float>>(&a))
      v.insert(v.end(), f->begin(), f->end());
  }
  return v;
}

// Where the numeric literals stand in the line: a token starting with a digit or with '-'
// and a digit, not inside an identifier (GL_LIGHT0, positions0).
std::vector<std::pair<std::size_t, std::size_t>> numberTokens(const std::string& s) {
  std::vector<std::pair<std::size_t, std::size_t>> tokens;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    const bool prevWord = i > 0 && (std::isalnum(static_cast<unsigned char>(s[i - 1])) ||
                                    s[i - 1] == '_' || s[i - 1] == '.');
    const bool digit = std::isdigit(static_cast<unsigned char>(c)) != 0;
    const bool minus =
        c == '-' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1]));
    if (prevWord || (!digit && !minus)) {
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
        while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
      } else {
        ++i;
      }
      continue;
    }
    const std::size_t begin = i++;
    while (i < s.size()) {
      const char d = s[i];
      if (std::isdigit(static_cast<unsigned char>(d)) || d == '.' || d == 'e' || d == 'E' ||
          ((d == '-' || d == '+') && (s[i - 1] == 'e' || s[i - 1] == 'E')))
        ++i;
      else
        break;
    }
    tokens.emplace_back(begin, i);
  }
  return tokens;
}

std::string num(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", double(v));
  return text;
}

std::string vec3Text(const glm::vec3& v) { return num(v.x) + ", " + num(v.y) + ", " + num(v.z); }

bool sameFloats(const std::vector<float>& a, const glm::mat4& m) {
  if (a.size() != 16) return false;
  const float* p = glm::value_ptr(m);
  for (int i = 0; i < 16; ++i)
    if (a[std::size_t(i)] != p[i]) return false;
  return true;
}

std::string projectionNote(const scene::Camera& c, const std::vector<float>& loaded, int width,
                           int height) {
  std::string note;
  if (c.projection == scene::Projection::Perspective) {
    const float aspect = height > 0 ? float(width) / float(height) : 1.0f;
    const float t = c.zNear * std::tan(c.fovY * 3.14159265358979f / 360.0f);
    note = "= gluPerspective(" + num(c.fovY) + ", " + num(aspect) + ", " + num(c.zNear) + ", " +
           num(c.zFar) + "), i.e. glFrustum(" + num(-t * aspect) + ", " + num(t * aspect) + ", " +
           num(-t) + ", " + num(t) + ", " + num(c.zNear) + ", " + num(c.zFar) + ")";
  } else {
    note = "= glOrtho(" + num(c.ortho[0]) + ", " + num(c.ortho[1]) + ", " + num(c.ortho[2]) + ", " +
           num(c.ortho[3]) + ", " + num(c.zNear) + ", " + num(c.zFar) + ")";
  }
  // Row 1 negated (element [1][1] of the column-major array is index 5): the y flip of a
  // buffer whose rows are stored top first.
  if (loaded.size() == 16 && loaded[5] < 0) note += ", then y negated (row 1) for the buffer";
  return note;
}

std::string lookAtText(const scene::Camera& c) {
  return "gluLookAt(" + vec3Text(c.eye) + ", " + vec3Text(c.center) + ", " + vec3Text(c.up) + ")";
}

std::string objectNote(const scene::Scene& s, int k) {
  std::string note = "= " + lookAtText(s.camera);
  if (k < 0 || std::size_t(k) >= s.objects.size()) return note;
  const scene::Object& o = s.objects[std::size_t(k)];
  if (o.translate != glm::vec3(0.0f)) note += "; glTranslatef(" + vec3Text(o.translate) + ")";
  if (o.rotate)
    note += "; glRotatef(" + num(o.rotate->angle) + ", " + vec3Text(o.rotate->axis) + ")";
  if (o.scale != glm::vec3(1.0f)) note += "; glScalef(" + vec3Text(o.scale) + ")";
  return note + "  (object " + std::to_string(k) + ")";
}

struct MaterialCall {
  std::size_t line;
  int object;
  std::string pname;
  bool front, back;
};

}  // namespace

std::vector<ListingLine> listingModel(const gl::CallTrace& trace, const scene::Scene& scene) {
  std::vector<ListingLine> lines;
  lines.reserve(trace.calls.size());
  std::vector<MaterialCall> materials;
  const int objectCount = int(scene.objects.size());
  int drawn = 0;                // objects drawn so far: the next draw is object `drawn`'s
  bool projectionMode = false;  // GL's initial matrix mode is GL_MODELVIEW
  for (std::size_t c = 0; c < trace.calls.size(); ++c) {
    const gl::Call& call = trace.calls[c];
    ListingLine line;
    line.text = call.text() + ";";
    const std::vector<float> values = numbers(call);
    const auto tokens = numberTokens(line.text);
    auto bind = [&](LiteralTarget target, int light, const std::string& key) {
      if (tokens.size() != values.size()) return;  // the listing's format is not understood
      for (std::size_t i = 0; i < tokens.size(); ++i) {
        Literal l;
        l.begin = tokens[i].first;
        l.end = tokens[i].second;
        l.value = values[i];
        l.target = target;
        l.component = int(i);
        l.light = light;
        l.key = key;
        line.literals.push_back(std::move(l));
      }
    };
    const std::string& name = call.name;
    if (name == "glDrawElements" || name == "glDrawArrays" || name == "glDrawRangeElements") {
      ++drawn;
    } else if (name == "glMatrixMode") {
      projectionMode = enumName(call, 0) == "GL_PROJECTION";
    } else if (name == "glLoadMatrixf") {
      const std::vector<float> m = numbers(call);
      if (projectionMode)
        line.note = projectionNote(scene.camera, m, trace.width, trace.height);
      else if (sameFloats(m, scene::viewMatrix(scene.camera)))
        line.note = "= " + lookAtText(scene.camera);
      else
        line.note = objectNote(scene, drawn);
    } else if (name == "glClearColor") {
      bind(LiteralTarget::Background, -1, "clear");
    } else if (name == "glLightModelfv" && enumName(call, 0) == "GL_LIGHT_MODEL_AMBIENT") {
      bind(LiteralTarget::ModelAmbient, -1, "model.ambient");
    } else if (name == "glLightfv" || name == "glLightf") {
      const int light = lightIndex(enumName(call, 0));
      const std::string p = enumName(call, 1);
      const std::string key = "L" + std::to_string(light) + "." + p;
      if (light < 0) {
      } else if (p == "GL_AMBIENT" || p == "GL_DIFFUSE" || p == "GL_SPECULAR") {
        bind(LiteralTarget::LightColor, light, key);
        for (Literal& l : line.literals)
          l.lightColor = p == "GL_AMBIENT"   ? scene::LightColor::Ambient
                         : p == "GL_DIFFUSE" ? scene::LightColor::Diffuse
                                             : scene::LightColor::Specular;
      } else if (p == "GL_POSITION") {
        bind(LiteralTarget::LightPosition, light, key);
      } else if (p == "GL_SPOT_DIRECTION") {
        bind(LiteralTarget::SpotDirection, light, key);
      } else if (p == "GL_SPOT_EXPONENT") {
        bind(LiteralTarget::SpotExponent, light, key);
      } else if (p == "GL_SPOT_CUTOFF") {
        bind(LiteralTarget::SpotCutoff, light, key);
      } else if (p == "GL_CONSTANT_ATTENUATION" || p == "GL_LINEAR_ATTENUATION" ||
                 p == "GL_QUADRATIC_ATTENUATION") {
        bind(LiteralTarget::Attenuation, light, key);
        for (Literal& l : line.literals)
          l.component = p == "GL_CONSTANT_ATTENUATION" ? 0 : p == "GL_LINEAR_ATTENUATION" ? 1 : 2;
      }
    } else if (name == "glMaterialfv" || name == "glMaterialf") {
      const std::string face = enumName(call, 0), p = enumName(call, 1);
      const bool front = face == "GL_FRONT" || face == "GL_FRONT_AND_BACK";
      const bool back = face == "GL_BACK" || face == "GL_FRONT_AND_BACK";
      if (p == "GL_SHININESS") {
        bind(LiteralTarget::Shininess, -1, "");
      } else if (p == "GL_AMBIENT" || p == "GL_DIFFUSE" || p == "GL_SPECULAR" ||
                 p == "GL_EMISSION") {
        bind(LiteralTarget::MaterialColor, -1, "");
        for (Literal& l : line.literals)
          l.materialColor = p == "GL_AMBIENT"    ? scene::MaterialColor::Ambient
                            : p == "GL_DIFFUSE"  ? scene::MaterialColor::Diffuse
                            : p == "GL_SPECULAR" ? scene::MaterialColor::Specular
                                                 : scene::MaterialColor::Emission;
      }
      if (!line.literals.empty()) materials.push_back({lines.size(), drawn, p, front, back});
    }
    lines.push_back(std::move(line));
  }
  // Each material call's value is GL's from its object up to the next call that sets the same
  // parameter of the same face.
  for (std::size_t m = 0; m < materials.size(); ++m) {
    const MaterialCall& call = materials[m];
    int endFront = objectCount, endBack = objectCount;
    bool frontFound = false, backFound = false;
    for (std::size_t n = m + 1; n < materials.size(); ++n) {
      if (materials[n].pname != call.pname) continue;
      if (!frontFound && materials[n].front) {
        endFront = materials[n].object;
        frontFound = true;
      }
      if (!backFound && materials[n].back) {
        endBack = materials[n].object;
        backFound = true;
      }
    }
    std::vector<int> front, back;
    for (int k = call.object; call.front && k < std::min(endFront, objectCount); ++k)
      front.push_back(k);
    for (int k = call.object; call.back && k < std::min(endBack, objectCount); ++k)
      back.push_back(k);
    std::string key = "M";
    for (int k : front) key += std::to_string(k) + ",";
    key += "|";
    for (int k : back) key += std::to_string(k) + ",";
    key += '.';
    key += call.pname;
    for (Literal& l : lines[call.line].literals) {
      l.frontObjects = front;
      l.backObjects = back;
      l.key = key;
    }
  }
  for (ListingLine& line : lines)
    for (Literal& l : line.literals) {
      l.key += '.';
      l.key += std::to_string(l.component);
    }
  return lines;
}

bool applyLiteral(scene::SceneEditor& editor, const Literal& literal, float value) {
  const scene::EditableState& st = editor.state();
  const int c = literal.component;
  auto setComponent = [&](auto v) {
    if (c >= 0 && c < int(v.length())) v[c] = value;
    return v;
  };
  const bool validLight = literal.light >= 0 && literal.light < scene::kMaxLights;
  const scene::Light* light = validLight ? &st.lights[std::size_t(literal.light)] : nullptr;
  switch (literal.target) {
    case LiteralTarget::Background:
      return editor.setBackground(setComponent(st.scene.image.background));
    case LiteralTarget::ModelAmbient:
      return editor.setModelAmbient(setComponent(st.scene.model.ambient));
    case LiteralTarget::LightColor: {
      if (!light) return false;
      const glm::vec4 now = literal.lightColor == scene::LightColor::Ambient   ? light->ambient
                            : literal.lightColor == scene::LightColor::Diffuse ? light->diffuse
                                                                               : light->specular;
      return editor.setLightColor(literal.light, literal.lightColor, setComponent(now));
    }
    case LiteralTarget::LightPosition:
      return light && editor.setLightPosition(literal.light, setComponent(light->position));
    case LiteralTarget::SpotDirection:
      return light && editor.setSpotDirection(literal.light, setComponent(light->spotDirection));
    case LiteralTarget::SpotExponent:
      return light && editor.setSpotExponent(literal.light, value);
    case LiteralTarget::SpotCutoff:
      return light && editor.setSpotCutoff(literal.light, value);
    case LiteralTarget::Attenuation:
      return light && editor.setAttenuation(literal.light, setComponent(light->attenuation));
    case LiteralTarget::MaterialColor:
    case LiteralTarget::Shininess: {
      const std::vector<int>& objects =
          literal.frontObjects.empty() ? literal.backObjects : literal.frontObjects;
      if (objects.empty() || std::size_t(objects.front()) >= st.scene.objects.size()) return false;
      const scene::Object& o = st.scene.objects[std::size_t(objects.front())];
      const scene::Material& m = literal.frontObjects.empty() && o.back ? *o.back : o.front;
      if (literal.target == LiteralTarget::Shininess)
        return editor.setShininessOf(literal.frontObjects, literal.backObjects, value);
      const glm::vec4 now = literal.materialColor == scene::MaterialColor::Ambient    ? m.ambient
                            : literal.materialColor == scene::MaterialColor::Diffuse  ? m.diffuse
                            : literal.materialColor == scene::MaterialColor::Specular ? m.specular
                                                                                      : m.emission;
      return editor.setMaterialColorOf(literal.frontObjects, literal.backObjects,
                                       literal.materialColor, setComponent(now));
    }
  }
  return false;
}

float dragStep(const Literal& literal) {
  switch (literal.target) {
    case LiteralTarget::LightPosition:
      return 0.02f;
    case LiteralTarget::SpotDirection:
      return 0.01f;
    case LiteralTarget::SpotExponent:
    case LiteralTarget::SpotCutoff:
    case LiteralTarget::Shininess:
      return 0.25f;
    case LiteralTarget::Attenuation:
      return 0.002f;
    default:
      return 0.005f;  // colours: 200 pixels from 0 to 1
  }
}

}  // namespace lightlab::window
