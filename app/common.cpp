#include "common.h"

#include "process.h"

#include "builtin_lists.h"
#include "builtin_scenes.h"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace lightlab::app {

std::optional<scene::Scene> loadSceneArg(const std::string& arg, std::string* text) {
  scene::LoadResult result;
  std::string source;
  if (std::filesystem::exists(arg) || arg.find('/') != std::string::npos ||
      arg.ends_with(".toml")) {
    // The loader refuses directories and files over its size limit before reading them.
    result = scene::loadScene(arg, &source);
    if (result.scene) {
      result.scene->name = std::filesystem::path(arg).stem().string();
      result.scene->sourcePath = arg;
    }
  } else if (const BuiltinScene* b = findBuiltin(arg)) {
    source = b->text;
    result = scene::parseScene(source, std::string("scenes/") + b->name + ".toml");
    if (result.scene) result.scene->name = b->name;
  } else {
    std::vector<std::string_view> names;
    for (const BuiltinScene& builtin : builtinScenes()) names.push_back(builtin.name);
    const auto suggestion = scene::closestName(arg, names);
    std::cerr << "lightlab: error: '" << arg << "' is neither a scene file nor a built-in scene"
              << (suggestion ? " (did you mean '" + std::string(*suggestion) + "'?)"
                             : std::string(" (lightlab gallery --list)"))
              << "\n";
    return std::nullopt;
  }
  for (const auto& d : result.diagnostics) std::cerr << d.format() << "\n";
  if (text) *text = source;
  return result.scene;
}

std::optional<std::vector<scene::Scene>> loadGallery() {
  std::vector<scene::Scene> scenes;
  for (const auto& b : builtinScenes()) {
    auto s = loadSceneArg(b.name);
    if (!s) return std::nullopt;
    scenes.push_back(std::move(*s));
  }
  return scenes;
}

bool parseSize(const std::string& text, int& width, int& height, std::string& error) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) {
    error = "--size '" + text + "': expected WxH, e.g. 1024x1024";
    return false;
  }
  if (w < 1 || h < 1 || w > 16384 || h > 16384 || std::int64_t(w) * h > (std::int64_t(1) << 26)) {
    error = "--size " + text + ": each side must be in [1, 16384] and the area at most 64 Mpixels";
    return false;
  }
  width = w;
  height = h;
  return true;
}

void selectDriver(const std::string& driver) {
  // OSMesa reads GALLIUM_DRIVER once, at the first context: set it before any context exists.
  for (const auto& [name, value] : gl::driverEnvironment(driver))
    ::setenv(name.c_str(), value.c_str(), 1);
}

CLI::Option* addDriverOption(CLI::App& cmd, std::string& driver, const std::string& help) {
  return cmd.add_option("--driver", driver, help)
      ->check(CLI::IsMember(gl::galliumDrivers()))
      ->capture_default_str();
}

int useDriver(const std::string& command, const std::string& driver, gl::BackendKind backend) {
  if (std::string refusal = gl::backendRefusal(driver, backend); !refusal.empty()) {
    std::cerr << "lightlab " << command << ": error: --driver " << driver << ": " << refusal
              << "\n";
    return kExitBadInput;
  }
  if (std::string missing = gl::driverMissing(driver); !missing.empty()) {
    std::cerr << "lightlab " << command << ": error: --driver " << driver << ": " << missing
              << "\n";
    return kExitEnvironment;
  }
  selectDriver(driver);
  return kExitOk;
}

int useDriver(const std::string& command, const std::string& driver) {
  return useDriver(command, driver, gl::defaultBackend(driver));
}

std::string vertexLevelSkipped(const std::string& driver, const std::vector<std::string>& levels) {
  bool asked = levels.empty();
  for (const std::string& l : levels) asked = asked || std::string("vertex").rfind(l, 0) == 0;
  if (!asked || driver == "llvmpipe") return {};
  if (driver == "zink")
    return "vertex level skipped on zink: GL_FEEDBACK on zink crashes (SIGSEGV) or does not "
           "return (docs/zink.md)\n";
  return "vertex level skipped on " + driver + ": it crashes in feedback mode (docs/llvmpipe.md)\n";
}

double glChildTimeout() {
  if (const char* text = std::getenv("LIGHTLAB_GL_CHILD_TIMEOUT")) {
    char* end = nullptr;
    const double seconds = std::strtod(text, &end);
    if (end != text && *end == '\0' && seconds > 0) return seconds;
  }
  return 1800;
}

std::string glChildFailure(const std::string& what, const ChildResult& ran) {
  return what + " failed (" + ran.status() +
         (ran.timedOut ? "; the limit is LIGHTLAB_GL_CHILD_TIMEOUT's, in seconds" : "") + ")";
}

std::string selfPath() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

verify::ProbeChildRunner probeChildProcess() {
  return [](const verify::ProbeChildRequest& r) -> std::string {
    ChildOptions child;
    child.argv = {selfPath(),
                  "compare",
                  r.scene,
                  "--size",
                  std::to_string(r.width) + "x" + std::to_string(r.height),
                  "--driver",
                  r.driver,
                  "--probe-child-in",
                  r.inPath,
                  "--probe-child-out",
                  r.outPath};
    // OSMesa reads GALLIUM_DRIVER once per process: another driver needs another process.
    child.env = gl::driverEnvironment(r.driver);
    child.out = ChildStream::Null;
    child.timeoutSeconds = glChildTimeout();
    const ChildResult ran = runProcess(child);
    if (ran.ok()) return {};
    return glChildFailure("the " + r.driver + " child process", ran);
  };
}

std::string builtinListName(const std::string& file) {
  return std::string(kBuiltinListPrefix) + file;
}

std::string defaultStabilityExpectedFile() { return builtinListName("expected_stability.json"); }

bool readTextFile(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return !in.bad();
}

bool readListText(const std::string& name, std::string& text, std::string& error) {
  if (name.rfind(kBuiltinListPrefix, 0) == 0) {
    const char* builtin = builtinList(std::string_view(name).substr(kBuiltinListPrefix.size()));
    if (!builtin) {
      error = "no built-in list '" + name + "' (there are " +
              builtinListName("expected_deviations.json") + " and " +
              defaultStabilityExpectedFile() + ")";
      return false;
    }
    text = builtin;
    return true;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(name, ec)) {
    error = std::filesystem::exists(name, ec) ? "not a regular file" : "no such file";
    return false;
  }
  if (!readTextFile(name, text)) {
    error = "cannot read";
    return false;
  }
  return true;
}

std::string sceneHash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

image::Metadata metadataFor(const Provenance& p) {
  image::Metadata m;
  m.attributes = {{"lightlab:GL_RENDERER", p.renderer},
                  {"lightlab:GL_VERSION", p.version},
                  {"lightlab:commit", p.commit},
                  {"lightlab:cpu", p.cpuFeatures},
                  {"lightlab:LP_NUM_THREADS", p.lpNumThreads},
                  {"lightlab:scene_hash", p.sceneHash},
                  {"lightlab:values", "linear"}};
  return m;
}

std::string versionString() { return verify::versionLine(); }

Progress::Progress(std::string what, std::size_t total)
    : what_(std::move(what)), total_(total), tty_(::isatty(2) != 0) {}

void Progress::step(const std::string& item) {
  ++done_;
  if (!tty_) return;
  std::fprintf(stderr, "\r\033[K%s [%zu/%zu] %s", what_.c_str(), done_, total_, item.c_str());
  std::fflush(stderr);
}

Progress::~Progress() {
  if (tty_ && done_ > 0) std::fprintf(stderr, "\r\033[K");
}

}  // namespace lightlab::app
