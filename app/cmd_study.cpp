// lightlab study [SCENE…] --report DIR: error against run time.
//
// 1. Per scene, every renderer and variant — GL llvmpipe, GL softpipe (a child process: OSMesa
//    reads GALLIUM_DRIVER once per process), the reference in float (specialized on the key, on
//    the fast and the scalar path, and generic), double and long double — with its error against
//    the truth, the reference in long double (its own error is 0 by definition), and its run time:
//    context creation and first frame apart, then the median of several frames. A table and a
//    log–log chart of error against time, the Pareto front marked.
// 2. The shading study of the lecture's 7.3: flat, Gouraud and Phong on one sphere at 8 to 256
//    slices against the exact sphere (ray-cast per pixel, lit in long double), in 8-bit
//    levels, for the reference and for genuine GL (Phong by probe points): which method
//    reaches a given error fastest.
//
// The measurements and the report are lib/verify's (study.h, study_report.h); this file parses
// the options, starts the softpipe child and prints the summary.
#include "common.h"
#include "process.h"

#include "compare/format.h"
#include "image/atomic_file.h"
#include "scene/prepared.h"
#include "verify/study.h"
#include "verify/study_report.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>

namespace lightlab::app {
namespace {

namespace fs = std::filesystem;
namespace study = verify::study;
using Clock = std::chrono::steady_clock;
using compare::formatMs;
using compare::formatNumber;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct StudyArgs {
  std::vector<std::string> scenes;
  std::string report = "study", size;
  int runs = 5;
  int threads = 0;  // the reference's (0: every core)
  std::vector<int> slices{8, 16, 32, 64, 128, 256};
  int shadingSize = 256;
  bool noShading = false, shadingOnly = false, noSoftpipe = false;
  std::string childDriver, childOut;  // internal: one GL driver in a child process
  study::StudyOptions options() const {
    study::StudyOptions o;
    o.runs = runs;
    o.threads = threads;
    o.slices = slices;
    o.shadingSize = shadingSize;
    o.noSoftpipe = noSoftpipe;
    return o;
  }
};

// The child: one driver, the scene, a raw float image (alpha −1 where not covered) and one
// JSON line on stdout (study::childResult).
int runChild(const StudyArgs& a) {
  selectDriver(a.childDriver);
  auto fail = [&](const std::string& e, int code) {
    std::cout << study::childFailure(e, code).dump() << "\n";
    return code;
  };
  if (a.scenes.size() != 1) return fail("the child renders one scene", kExitBadInput);
  auto scene = loadSceneArg(a.scenes[0]);
  if (!scene) return fail("cannot load the scene", kExitBadInput);
  int width = 0, height = 0;
  std::string error;
  if (!a.size.empty() && !parseSize(a.size, width, height, error))
    return fail(error, kExitBadInput);
  const scene::PreparedScene prepared = scene::prepare(*scene, width, height);
  study::GlOutcome g =
      study::runGl(*scene, prepared, a.childDriver, a.runs, gl::PixelFormat::RGBA32F, a.threads);
  const nlohmann::json line = study::childResult(g, (fs::path(a.childOut) / "gl.f32").string(),
                                                 prepared.width, prepared.height);
  std::cout << line.dump() << "\n";
  return line.value("ok", false) ? kExitOk : line.value("exit", kExitFailed);
}

// Runs `lightlab study --child-driver D` on one scene and reads back its image and timing.
study::GlOutcome askChild(const std::string& sceneArg, const std::string& driver,
                          const StudyArgs& a, const fs::path& dir, int width, int height) {
  study::GlOutcome out;
  const std::string self = selfPath();
  if (self.empty()) {
    out.error = "cannot find this program's path";
    return out;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  ChildOptions child;
  child.argv = {self,
                "study",
                "--child-driver",
                driver,
                "--child-out",
                dir.string(),
                "--runs",
                std::to_string(a.runs),
                "--threads",
                std::to_string(a.threads),
                "--size",
                std::to_string(width) + "x" + std::to_string(height),
                sceneArg};
  child.out = ChildStream::Capture;
  child.err = ChildStream::Null;
  child.timeoutSeconds = glChildTimeout();
  const ChildResult ran = runProcess(child);
  if (!ran.started) {
    out.error = "cannot start a child process (" + ran.startError + ")";
    return out;
  }
  return study::readChildResult(ran.out,
                                ran.timedOut ? glChildFailure("the child", ran) : ran.status(),
                                (dir / "gl.f32").string(), width, height);
}

int runStudy(const StudyArgs& a) {
  if (!a.childDriver.empty()) return runChild(a);
  const auto start = Clock::now();
  if (a.runs < 1 || a.runs > 1000) {
    std::cerr << "lightlab study: error: --runs " << a.runs << ": must be in [1, 1000]\n";
    return kExitBadInput;
  }
  for (int s : a.slices)
    if (s < 3 || s > scene::kMaxTessellation) {
      std::cerr << "lightlab study: error: --slices " << s << ": must be in [3, 4096]\n";
      return kExitBadInput;
    }
  if (a.shadingSize < 16 || a.shadingSize > 4096) {
    std::cerr << "lightlab study: error: --shading-size " << a.shadingSize
              << ": must be in [16, 4096]\n";
    return kExitBadInput;
  }
  int width = 0, height = 0;
  if (!a.size.empty()) {
    std::string error;
    if (!parseSize(a.size, width, height, error)) {
      std::cerr << "lightlab study: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  // The scenes, loaded before anything runs (a bad argument is exit 2 at once).
  struct Input {
    scene::Scene scene;
    std::string arg, text;
  };
  std::vector<Input> inputs;
  if (!a.shadingOnly) {
    std::vector<std::string> names = a.scenes;
    if (names.empty()) {
      auto all = loadGallery();
      if (!all) return kExitBadInput;
      for (const auto& s : *all) names.push_back(s.name);
    }
    for (const auto& n : names) {
      std::string text;
      auto s = loadSceneArg(n, &text);
      if (!s) return kExitBadInput;
      inputs.push_back({std::move(*s), n, std::move(text)});
    }
  }
  std::error_code ec;
  fs::create_directories(a.report, ec);
  if (ec || !fs::is_directory(a.report)) {
    std::cerr << "lightlab study: error: --out " << a.report << ": cannot create the directory ("
              << ec.message() << ")\n";
    return kExitBadInput;
  }
  selectDriver("llvmpipe");  // this process's GL; softpipe runs in children
  const fs::path childDir = fs::path(a.report) / ".child";

  const study::StudyOptions options = a.options();
  std::size_t steps = a.noShading ? 0 : study::shadingSteps(options);
  for (const Input& in : inputs) steps += study::sceneSteps(in.scene);
  Progress progress("study", steps);
  const study::Step step = [&](const std::string& what) { progress.step(what); };
  const study::OtherDriver otherDriver = [&](const std::string& sceneArg, const std::string& driver,
                                             int w, int h) {
    return askChild(sceneArg, driver, a, childDir, w, h);
  };
  std::vector<study::SceneStudy> studies;
  int exitCode = kExitOk;
  for (const Input& in : inputs) {
    studies.push_back(study::studyScene(in.scene, in.arg, sceneHash(in.text), options, width,
                                        height, otherDriver, step));
    if (!studies.back().error.empty()) exitCode = kExitFailed;
  }
  fs::remove_all(childDir, ec);
  std::optional<study::ShadingStudy> shading;
  if (!a.noShading) {
    shading = study::studyShading(options, loadSceneArg("shading-gouraud"), step);
    if (!shading->error.empty()) exitCode = kExitFailed;
  }
  const double total = since(start);
  const study::StudyReport report =
      study::makeReport(std::move(studies), std::move(shading), a.runs, a.threads, total);

  for (const auto& [file, content] :
       {std::pair{fs::path(a.report) / "study.json", study::reportJson(report).dump(2) + "\n"},
        std::pair{fs::path(a.report) / "index.html", study::reportHtml(report)}}) {
    if (auto e = image::writeFileAtomic(file.string(), content); !e.empty()) {
      std::cerr << "lightlab study: error: " << e << "\n";
      return kExitBadInput;
    }
  }

  // The summary: one line per variant, then the shading answer.
  for (const auto& st : report.scenes) {
    std::cout << st.name << ":";
    if (!st.error.empty()) std::cout << " error: " << st.error;
    std::cout << "\n";
    for (const auto& v : st.variants) {
      std::cout << "  " << v.name << ": ";
      if (!v.ran)
        std::cout << v.why << "\n";
      else if (v.truth)
        std::cout << "truth, " << formatMs(v.time()) << "\n";
      else
        std::cout << "max " << formatNumber(v.error.maxAbs) << ", mean "
                  << formatNumber(v.error.meanAbs) << ", " << formatMs(v.time())
                  << (v.pareto ? " (Pareto)" : "") << "\n";
    }
  }
  if (report.shading && report.shading->error.empty()) {
    std::cout << "shading (" << report.shading->size << "² pixels, 8-bit levels):\n";
    for (study::Metric m : {study::kInterior, study::kMean})
      for (const std::string& line : study::conclusion(*report.shading, m, report.answers[m]))
        std::cout << "  " << line << "\n";
  }
  std::cout << "study: " << report.scenes.size() << " scenes"
            << (a.noShading ? "" : " and the shading study") << ", " << formatNumber(total, 4)
            << " s → " << (fs::path(a.report) / "index.html").string() << "\n";
  return exitCode;
}

}  // namespace

Runner addStudy(CLI::App& cmd) {
  auto a = std::make_shared<StudyArgs>();
  cmd.footer(
      "Exit status: 0 every measurement was made; 1 one failed (the page says which); 2 bad "
      "usage, scene or output folder.");
  cmd.add_option("scenes", a->scenes, "scene files or built-in names (default: the gallery)");
  cmd.add_option("-o,--out,-r,--report", a->report, "report directory (--report: the older name)")
      ->capture_default_str();
  cmd.add_option("--runs", a->runs, "frames timed after the first (the median is reported)")
      ->capture_default_str();
  cmd.add_option("--threads", a->threads, "the reference's threads (0: every core)")
      ->capture_default_str();
  cmd.add_option("--size", a->size, "image size WxH for every scene (default: each scene's)");
  cmd.add_option("--slices", a->slices, "the shading study's tessellations, e.g. 8,16,32")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->capture_default_str();
  cmd.add_option("--shading-size", a->shadingSize, "the shading study's image side (pixels)")
      ->capture_default_str();
  cmd.add_flag("--no-shading", a->noShading, "leave out the shading study");
  cmd.add_flag("--shading-only", a->shadingOnly, "only the shading study");
  cmd.add_flag("--no-softpipe", a->noSoftpipe, "leave out GL softpipe (slow)");
  cmd.add_option("--child-driver", a->childDriver)->group("");  // internal
  cmd.add_option("--child-out", a->childOut)->group("");
  return [a] { return runStudy(*a); };
}

}  // namespace lightlab::app
