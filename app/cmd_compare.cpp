// lightlab compare SCENE --out DIR: GL against the reference at every level; images,
// heatmaps, class masks, JSON; an idiff-like summary on stdout.
#include "common.h"

#include "verify/comparison.h"
#include "verify/scene_stability.h"

#include "image/atomic_file.h"

#include <filesystem>
#include <iostream>

namespace lightlab::app {
namespace {

struct CompareArgs {
  std::string scene, out = "compare", driver = "llvmpipe", size;
  std::vector<std::string> levels;
  std::string probeIn, probeOut;  // internal: the child process of the probe level
  std::size_t probeChunk = 0;     // internal: probes per chunk (tests force small chunks)
  bool noSoftpipe = false, noStability = false;
  std::string stabilityExpected;
};

int runCompare(const CompareArgs& a) {
  std::string text;
  auto scene = loadSceneArg(a.scene, &text);
  if (!scene) return kExitBadInput;
  verify::CompareOptions o;
  o.outDir = a.out;
  o.levels = a.levels;
  o.driver = a.driver;
  o.probeChunk = a.probeChunk;
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, o.width, o.height, error)) {
      std::cerr << "lightlab compare: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  if (int e = useDriver("compare", a.driver); e != kExitOk) return e;
  // The probe level's child writes only its --probe-child-out file: no --out folder (it was
  // created as ./compare, empty, wherever compare or conform ran).
  if (!a.probeIn.empty()) {
    const verify::ProbeChildOutcome child =
        verify::runProbeChild(*scene, o.width, o.height, a.driver, a.probeIn, a.probeOut);
    if (!child.error.empty()) std::cerr << "lightlab compare: error: " << child.error << "\n";
    return child.exitCode;
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) {
    std::cerr << "lightlab compare: error: --out " << a.out << ": " << ec.message() << "\n";
    return kExitBadInput;
  }
  if (!a.noSoftpipe) o.probeChild = probeChildProcess();
  std::cout << vertexLevelSkipped(a.driver, a.levels);
  compare::SceneResult c = verify::compareScene(*scene, o);
  c.sceneHash = sceneHash(text);
  if (!a.noStability && c.exitCode != kExitEnvironment && scene::glRefusals(*scene).empty()) {
    const std::string listName =
        a.stabilityExpected.empty() ? defaultStabilityExpectedFile() : a.stabilityExpected;
    std::string listText, error;
    if (!readListText(listName, listText, error)) {
      std::cerr << "lightlab compare: error: --stability-expected " << listName << ": " << error
                << "\n";
      return kExitBadInput;
    }
    verify::SceneStabilityChecks checks(listName, listText);
    c.stability = checks.forScene(*scene);
    // A deviation GL makes in this scene's regime that no known-deviation entry explains.
    if (c.stability.unexpectedDeviations() > 0 && c.exitCode == kExitOk) c.exitCode = kExitFailed;
  }
  std::cout << compare::summary(c);
  const nlohmann::json j = compare::toJson(c);
  const std::string path = (std::filesystem::path(a.out) / scene->name / "compare.json").string();
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (auto e = image::writeFileAtomic(path, j.dump(2) + "\n"); !e.empty()) {
    std::cerr << "lightlab compare: error: " << e << "\n";
    return kExitBadInput;
  }
  if (!c.error.empty()) std::cerr << "lightlab compare: error: " << c.error << "\n";
  return c.exitCode;
}

}  // namespace

Runner addCompare(CLI::App& cmd) {
  auto a = std::make_shared<CompareArgs>();
  cmd.footer(
      "Exit status: 0 every level passed, 1 GL and the reference disagree beyond the "
      "tolerance (docs/tolerance.md), 2 bad input, 3 no GL context.");
  cmd.add_option("scene", a->scene, "scene file or built-in scene name")->required();
  cmd.add_option("-o,--out", a->out, "output directory (DIR/<scene>/…)")->capture_default_str();
  cmd.add_option("--level", a->levels,
                 "only these levels: raster (raster-float, raster-rgba8), vertex, probe "
                 "(probe-llvmpipe, probe-softpipe)");
  cmd.add_flag("--no-softpipe", a->noSoftpipe, "probe level on the chosen driver only");
  cmd.add_flag("--no-stability", a->noStability,
               "leave out the stability cases that concern the scene (lightlab stability)");
  cmd.add_option("--stability-expected", a->stabilityExpected,
                 "known stability deviations (default: the built-in copy of "
                 "tests/expected_stability.json)");
  cmd.add_option("--probe-child-in", a->probeIn)->group("");
  cmd.add_option("--probe-child-out", a->probeOut)->group("");
  cmd.add_option("--probe-chunk", a->probeChunk)->check(CLI::PositiveNumber)->group("");
  addDriverOption(cmd, a->driver);
  cmd.add_option("--size", a->size, "image size WxH (default: the scene's)");
  return [a] { return runCompare(*a); };
}

}  // namespace lightlab::app
