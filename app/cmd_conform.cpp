// lightlab conform [SCENE…] --report DIR: compare over the gallery (default) or the given
// scenes; a self-contained HTML report and the same in JSON.
#include "common.h"

#include "verify/comparison.h"
#include "verify/scene_stability.h"

#include "builtin_scenes.h"
#include "image/atomic_file.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace lightlab::app {
namespace {

namespace fs = std::filesystem;

struct ConformArgs {
  std::vector<std::string> scenes;
  std::string report = "conform", expected, baseline, junit, driver = "llvmpipe", size;
  std::vector<std::string> levels;
  int threads = 0;
  bool noSoftpipe = false, noStability = false, noExpected = false;
  std::string stabilityExpected;
};

int runConform(const ConformArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  compare::ConformReport report;
  const std::string expectedName =
      a.noExpected
          ? ""
          : (a.expected.empty() ? builtinListName("expected_deviations.json") : a.expected);
  if (!expectedName.empty()) {
    std::string text, error;
    if (!readListText(expectedName, text, error)) {
      std::cerr << "lightlab conform: error: --expected " << expectedName << ": " << error << "\n";
      return kExitBadInput;
    }
    if (!compare::parseExpected(text, expectedName, report.expected, error)) {
      std::cerr << "lightlab conform: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  nlohmann::json baseline;
  if (!a.baseline.empty()) {
    std::string text;
    if (!readTextFile(a.baseline, text)) {
      std::cerr << "lightlab conform: error: --baseline " << a.baseline << ": cannot read\n";
      return kExitBadInput;
    }
    try {
      baseline = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      std::cerr << "lightlab conform: error: --baseline " << a.baseline << ": " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  // Scenes: the given ones, else the gallery scenes GL can render.
  std::vector<std::pair<scene::Scene, std::string>> scenes;
  std::vector<std::string> names = a.scenes;
  if (names.empty())
    for (const auto& b : builtinScenes()) names.push_back(b.name);
  for (const auto& n : names) {
    std::string text;
    auto s = loadSceneArg(n, &text);
    if (!s) return kExitBadInput;
    if (a.scenes.empty() && !scene::glRefusals(*s).empty()) continue;  // reference-only
    scenes.emplace_back(std::move(*s), text);
  }
  std::error_code ec;
  fs::create_directories(a.report, ec);
  if (ec || !fs::is_directory(a.report)) {
    std::cerr << "lightlab conform: error: --out " << a.report << ": cannot create ("
              << ec.message() << ")\n";
    return kExitBadInput;
  }
  verify::CompareOptions o;
  o.outDir = a.report;
  o.levels = a.levels;
  o.driver = a.driver;
  if (!a.noSoftpipe) o.probeChild = probeChildProcess();
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, o.width, o.height, error)) {
      std::cerr << "lightlab conform: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  if (a.threads > 0) ::setenv("LP_NUM_THREADS", std::to_string(a.threads).c_str(), 1);
  if (int e = useDriver("conform", a.driver); e != kExitOk) return e;
  std::cout << vertexLevelSkipped(a.driver, a.levels);
  Progress progress("conform", scenes.size());
  const std::string stabilityName =
      a.noStability
          ? ""
          : (a.stabilityExpected.empty() ? defaultStabilityExpectedFile() : a.stabilityExpected);
  std::string stabilityText;
  if (!stabilityName.empty()) {
    std::string error;
    if (!readListText(stabilityName, stabilityText, error)) {
      std::cerr << "lightlab conform: error: --stability-expected " << stabilityName << ": "
                << error << "\n";
      return kExitBadInput;
    }
  }
  verify::SceneStabilityChecks stabilityChecks(stabilityName, stabilityText);
  for (const auto& [s, text] : scenes) {
    progress.step(s.name);
    compare::SceneResult r = verify::compareScene(s, o);
    r.sceneHash = sceneHash(text);
    if (r.exitCode == kExitEnvironment) {
      std::cerr << "lightlab conform: error: " << r.error << "\n";
      return kExitEnvironment;
    }
    if (!a.noStability && scene::glRefusals(s).empty()) r.stability = stabilityChecks.forScene(s);
    if (report.provenance.fields.empty()) report.provenance = r.provenance;
    report.scenes.push_back(std::move(r));
  }
  compare::applyExpected(report);
  if (!a.baseline.empty()) report.changes = compare::diffBaseline(report, baseline);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  int unexplained = 0;
  for (const auto& r : report.scenes) {
    std::cout << compare::summary(r);
    unexplained += !r.explained();
  }
  for (const auto& c : report.changes) std::cout << c << "\n";
  for (const auto& s : report.staleExpected) std::cout << "stale known deviation: " << s << "\n";

  auto write = [&](const fs::path& path, const std::string& text) {
    if (auto e = image::writeFileAtomic(path.string(), text); !e.empty()) {
      std::cerr << "lightlab conform: error: " << e << "\n";
      return false;
    }
    return true;
  };
  for (const auto& r : report.scenes) {
    fs::create_directories(fs::path(a.report) / r.scene, ec);
    if (!write(fs::path(a.report) / r.scene / "index.html",
               compare::scenePageHtml(r, r.provenance)))
      return kExitBadInput;
  }
  if (!write(fs::path(a.report) / "conform.json", compare::toJson(report).dump(2) + "\n") ||
      !write(fs::path(a.report) / "index.html", compare::indexHtml(report)))
    return kExitBadInput;
  if (!a.junit.empty() && !write(a.junit, compare::junitXml(report))) return kExitBadInput;
  std::cout << "conform: " << report.scenes.size() << " scenes, " << unexplained
            << " with unexplained failures, " << report.seconds << " s → "
            << (fs::path(a.report) / "index.html").string() << "\n";
  return unexplained ? kExitFailed : kExitOk;
}

}  // namespace

Runner addConform(CLI::App& cmd) {
  auto a = std::make_shared<ConformArgs>();
  cmd.footer(
      "Exit status: 0 every disagreement is explained by the known deviations (--expected); 1 a "
      "disagreement or a stability deviation they do not explain; 2 bad usage, scene, list or "
      "output folder; 3 environment (no GL context).");
  cmd.add_option("scenes", a->scenes, "scene files or built-in names (default: the gallery)");
  cmd.add_option("-o,--out,-r,--report", a->report, "report directory (--report: the older name)")
      ->capture_default_str();
  cmd.add_option("--expected", a->expected,
                 "JSON list of known GL deviations (default: the built-in copy of "
                 "tests/expected_deviations.json)");
  cmd.add_flag("--no-expected", a->noExpected, "no known deviations: every disagreement fails");
  cmd.add_option("--baseline", a->baseline, "an earlier conform.json: report what changed");
  cmd.add_option("--junit", a->junit, "also write a JUnit XML file");
  cmd.add_option("--level", a->levels,
                 "only these levels: raster (raster-float, raster-rgba8), vertex, probe "
                 "(probe-llvmpipe, probe-softpipe)");
  cmd.add_flag("--no-softpipe", a->noSoftpipe, "probe level on the chosen driver only");
  cmd.add_flag("--no-stability", a->noStability,
               "leave out the stability cases that concern each scene (lightlab stability)");
  cmd.add_option("--stability-expected", a->stabilityExpected,
                 "known stability deviations (default: the built-in copy of "
                 "tests/expected_stability.json)");
  cmd.add_option("--threads", a->threads, "llvmpipe threads (LP_NUM_THREADS); 0: all cores");
  addDriverOption(cmd, a->driver);
  cmd.add_option("--size", a->size, "image size WxH for every scene (default: each scene's)");
  return [a] { return runConform(*a); };
}

}  // namespace lightlab::app
