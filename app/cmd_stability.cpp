// lightlab stability --report DIR: the stiff and extreme cases (docs/stability.md), each on GL
// llvmpipe (feedback and probe), GL softpipe (probe) and the reference in float and double,
// against the truth (the reference in __float128); one line per case with its verdict.
//
// OSMesa reads GALLIUM_DRIVER once per process: each driver runs in a child process (this
// program again, with --child-driver), which prints one JSON line per case. A child that dies
// (GL must not terminate on any input, §2.1.1) is restarted after the case it died in, and that
// case is a deviation.
#include "common.h"
#include "process.h"

#include "gl/backend.h"
#include "image/atomic_file.h"
#include "verify/stability/cases.h"
#include "verify/stability/evaluate.h"
#include "verify/stability/gl_run.h"
#include "verify/stability/report.h"
#include "verify/stability/verdict.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace lightlab::app {
namespace {

namespace fs = std::filesystem;
using namespace verify::stability;

struct StabilityArgs {
  std::string report = "stability";
  std::uint64_t seed = kDefaultSeed;
  std::vector<std::string> filters;
  std::string expected;
  bool noExpected = false;
  bool list = false;
  std::vector<std::string> drivers{"llvmpipe", "softpipe"};
  bool verifyRepro = true;
  // Internal: run one driver's GL levels (--child-driver), or reproduce one probe.
  std::string childDriver;
  std::size_t childFrom = 0;
  std::string childRepro;
  std::size_t childProbe = 0;
  std::string childOut;
  bool childRaster = false;
};

bool selected(const Case& c, const std::vector<std::string>& filters) {
  if (filters.empty()) return true;
  for (const std::string& f : filters)
    if (c.name.find(f) != std::string::npos) return true;
  return false;
}

std::vector<Case> selectedCases(const StabilityArgs& a) {
  std::vector<Case> cases;
  for (Case& c : stabilityCases(a.seed))
    if (selected(c, a.filters)) cases.push_back(std::move(c));
  return cases;
}

gl::BackendResult tinyBackend(const std::string& driver) {
  gl::BackendOptions options;
  options.kind = gl::defaultBackend(driver);  // zink: EGL
  options.driver = driver;
  options.width = options.height = 1;
  options.format = gl::PixelFormat::RGBA32F;
  return gl::createBackend(options);
}

// --- the child processes ---------------------------------------------------------------------

int runChild(const StabilityArgs& a) {
  selectDriver(a.childDriver);
  const std::vector<Case> cases = selectedCases(a);
  gl::BackendResult created = tinyBackend(a.childDriver);
  if (!created.backend) {
    std::cout << "ERROR\t" << created.error << std::endl;
    return kExitEnvironment;
  }
  const gl::ContextInfo info = created.backend->info();
  std::cout << "INFO\t" << info.renderer << "\t" << info.version << std::endl;
  // softpipe crashes in feedback mode (docs/stability.md), zink crashes or never returns
  // (docs/zink.md): the probe level only.
  const bool feedback =
      info.renderer.rfind("softpipe", 0) != 0 && info.renderer.rfind("zink", 0) != 0;
  for (std::size_t i = a.childFrom; i < cases.size(); ++i) {
    std::cout << "START\t" << i << std::endl;
    const GlCaseRun run = runCaseOnGl(*created.backend, cases[i], feedback);
    std::cout << "CASE\t" << i << "\t" << toJson(run).dump() << std::endl;
  }
  return kExitOk;
}

int runReproChild(const StabilityArgs& a) {
  selectDriver(a.childDriver);
  for (const Case& c : stabilityCases(a.seed)) {
    if (c.name != a.childRepro) continue;
    gl::BackendResult created = tinyBackend(a.childDriver);
    if (!created.backend) {
      std::cerr << created.error << "\n";
      return kExitEnvironment;
    }
    // The expected value is passed in the output file's first line by the parent.
    std::string expected;
    {
      std::ifstream in(a.childOut);
      std::getline(in, expected);
    }
    const Reproduction r =
        reproduce(*created.backend, c, a.childProbe, a.childRaster,
                  "lightlab stability case " + c.name + ", probe " + std::to_string(a.childProbe) +
                      " (" + c.probes.at(a.childProbe).label + "), " +
                      (a.childRaster ? "a flat-shaded triangle" : "a probe point") +
                      ", GALLIUM_DRIVER=" + a.childDriver,
                  expected);
    std::ofstream out(a.childOut, std::ios::binary | std::ios::trunc);
    out << r.program;
    std::cout << "COLOR\t" << r.color[0] << "\t" << r.color[1] << "\t" << r.color[2] << "\t"
              << r.color[3] << "\t" << r.error << std::endl;
    return out ? kExitOk : kExitFailed;
  }
  std::cerr << "no case " << a.childRepro << "\n";
  return kExitBadInput;
}

// --- the parent ------------------------------------------------------------------------------

// This program again: `stability --seed S [--filter F]…`, then `more`.
std::vector<std::string> childArgs(const StabilityArgs& a, std::vector<std::string> more) {
  std::vector<std::string> argv{selfPath(), "stability", "--seed", std::to_string(a.seed)};
  for (const std::string& f : a.filters) argv.insert(argv.end(), {"--filter", f});
  argv.insert(argv.end(), more.begin(), more.end());
  return argv;
}

struct DriverRun {
  std::string renderer, version, error;
  std::map<std::size_t, GlCaseRun> runs;
};

// One child per driver; restarted after a case it died in.
DriverRun runDriver(const StabilityArgs& a, const std::string& driver, std::size_t count) {
  DriverRun out;
  std::size_t from = 0;
  while (from < count) {
    ChildOptions child;
    child.argv = childArgs(a, {"--child-driver", driver, "--child-from", std::to_string(from)});
    child.out = ChildStream::Capture;
    child.err = ChildStream::Null;
    child.timeoutSeconds = glChildTimeout();
    const ChildResult ran = runProcess(child);
    if (!ran.started) {
      out.error = "cannot start a child process (" + ran.startError + ")";
      return out;
    }
    std::optional<std::size_t> started;
    std::istringstream lines(ran.out);
    std::string text;
    while (std::getline(lines, text)) {
      if (text.rfind("INFO\t", 0) == 0) {
        const std::size_t tab = text.find('\t', 5);
        out.renderer = text.substr(5, tab - 5);
        out.version = tab == std::string::npos ? "" : text.substr(tab + 1);
      } else if (text.rfind("ERROR\t", 0) == 0) {
        out.error = text.substr(6);
      } else if (text.rfind("START\t", 0) == 0) {
        started = std::stoul(text.substr(6));
      } else if (text.rfind("CASE\t", 0) == 0) {
        const std::size_t tab = text.find('\t', 5);
        const std::size_t index = std::stoul(text.substr(5, tab - 5));
        try {
          out.runs[index] = glCaseRunFromJson(nlohmann::json::parse(text.substr(tab + 1)));
        } catch (const std::exception& e) {
          GlCaseRun bad;
          bad.error = std::string("unreadable child output: ") + e.what();
          out.runs[index] = bad;
        }
        started.reset();
        from = index + 1;
      }
    }
    if (!out.error.empty()) return out;
    if (from >= count) break;
    if (!started) {
      out.error = "the " + driver + " child process gave no result (" + ran.status() + ")";
      if (ran.timedOut) out.error = glChildFailure("the " + driver + " child process", ran);
      return out;
    }
    // It died inside case `started`.
    GlCaseRun crashed;
    crashed.crashed = true;
    crashed.crash = ran.status();
    out.runs[*started] = crashed;
    from = *started + 1;
  }
  return out;
}

// The reproduction of a deviation: the deciding finding's probe on its driver, in a fresh
// context (a child process), the C program compiled and run when a C compiler is there.
std::optional<ReproductionFiles> writeReproduction(const StabilityArgs& a, const CaseResult& r) {
  const Case& c = *r.c;
  const std::optional<ReproductionPlan> plan = planReproduction(r);
  if (!plan) return std::nullopt;
  const std::string& driver = plan->driver;
  ReproductionFiles files;
  files.caseName = c.name;
  files.dir = "repro/" + c.name;
  files.scene = "scene.toml";
  files.program = "repro.c";
  files.readme = "README.txt";
  files.driver = driver;
  const fs::path dir = fs::path(a.report) / files.dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return std::nullopt;
  const std::string expected = reproductionExpected(r, plan->probe);
  {
    std::ofstream seed(dir / files.program, std::ios::trunc);
    seed << expected << "\n";
  }
  ChildOptions repro;
  repro.argv = {selfPath(),      "stability", "--seed",        std::to_string(a.seed),
                "--child-repro", c.name,      "--child-probe", std::to_string(plan->probe)};
  if (plan->raster) repro.argv.push_back("--child-raster");
  repro.argv.insert(repro.argv.end(),
                    {"--child-driver", driver, "--child-out", (dir / files.program).string()});
  repro.out = ChildStream::Capture;
  repro.err = ChildStream::Stdout;
  repro.timeoutSeconds = glChildTimeout();
  const ChildResult reproRan = runProcess(repro);
  const std::string childOutput = reproRan.timedOut
                                      ? glChildFailure("the reproduction's child process", reproRan)
                                      : reproRan.out;

  // Compile and run it (the reproduction is checked, not assumed).
  files.verified = "not compiled (no C compiler, or --no-verify)";
  // The program is OSMesa's (cc -lOSMesa), and zink runs only through EGL.
  if (gl::defaultBackend(driver) != gl::BackendKind::OSMesa)
    files.verified = "not run: the program is OSMesa's, and " + driver + " runs only through EGL";
  else if (a.verifyRepro) {
    ChildOptions build;
    build.argv = {"cc", "-O0", "-w", "repro.c", "-o", "repro", "-lOSMesa", "-lm"};
    build.cwd = dir.string();
    build.out = ChildStream::File;
    build.outFile = (dir / "build.log").string();
    build.err = ChildStream::Stdout;
    const ChildResult built = runProcess(build);
    if (!built.notFound) {
      ChildResult ran;
      if (built.ok()) {
        ChildOptions run;
        run.argv = {(fs::absolute(dir) / "repro").string(), "out.ppm", "out.pfm"};
        run.cwd = dir.string();
        run.env = gl::driverEnvironment(driver);
        run.out = ChildStream::Capture;
        run.err = ChildStream::Null;
        run.timeoutSeconds = glChildTimeout();
        ran = runProcess(run);
      }
      files.verified = ran.ok() ? "compiled and run: " + ran.out : "the program failed: " + ran.out;
    }
    while (!files.verified.empty() && files.verified.back() == '\n') files.verified.pop_back();
    for (char& ch : files.verified)
      if (ch == '\n') ch = ';';
  }
  {
    std::ofstream out(dir / files.readme, std::ios::trunc);
    out << reproductionReadme(r, *plan, childOutput, files.verified);
  }
  {
    std::ofstream out(dir / files.scene, std::ios::trunc);
    out << sceneToml(c, plan->probe,
                     "lightlab stability case " + c.name + ": " + c.what + "\n" + r.why +
                         "\nSpecification: " + c.spec + "\nExpected at the probe: " + expected);
  }
  // The reproduction's scene as pictures: GL on the driver that deviated, and the reference
  // (`lightlab render`, a child each: this process's GL is llvmpipe whatever the driver).
  struct Picture {
    const char* file;
    const char* renderer;
    std::string* into;
  };
  for (const Picture& p : {Picture{"gl.png", "gl", &files.glPicture},
                           Picture{"reference.png", "reference", &files.referencePicture}}) {
    ChildOptions render;
    render.argv = {
        selfPath(),   "render",  (dir / files.scene).string(), "-o", (dir / p.file).string(),
        "--renderer", p.renderer};
    if (std::string(p.renderer) == "gl")
      render.argv.insert(render.argv.end(), {"--driver", driver});
    render.out = ChildStream::Null;
    render.err = ChildStream::Null;
    render.timeoutSeconds = glChildTimeout();
    if (runProcess(render).ok()) *p.into = p.file;
  }
  return files;
}

int runStability(const StabilityArgs& a) {
  if (!a.childRepro.empty()) return runReproChild(a);
  if (!a.childDriver.empty()) return runChild(a);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Case> cases = selectedCases(a);
  if (a.list) {
    for (const Case& c : cases)
      std::cout << familyName(c.family) << "\t" << c.name << "\t" << c.what << "\n";
    return kExitOk;
  }
  if (cases.empty()) {
    std::cerr << "lightlab stability: error: no case matches the filter\n";
    return kExitBadInput;
  }

  std::vector<ExpectedDeviation> expected;
  std::string expectedFile =
      a.noExpected ? "" : (a.expected.empty() ? defaultStabilityExpectedFile() : a.expected);
  if (!expectedFile.empty()) {
    std::string text, error;
    if (!readListText(expectedFile, text, error)) {
      std::cerr << "lightlab stability: error: --expected " << expectedFile << ": " << error
                << "\n";
      return kExitBadInput;
    }
    if (!parseExpectedStability(text, expectedFile, expected, error)) {
      std::cerr << "lightlab stability: error: " << error << "\n";
      return kExitBadInput;
    }
  }
  std::error_code ec;
  fs::create_directories(a.report, ec);
  if (ec) {
    std::cerr << "lightlab stability: error: --out " << a.report << ": " << ec.message() << "\n";
    return kExitBadInput;
  }

  for (const std::string& d : a.drivers)
    if (d == "zink") {
      // The verdicts have one place for llvmpipe's runs and one for softpipe's (verdict.h).
      std::cerr << "lightlab stability: error: --drivers zink: the suite judges llvmpipe and "
                   "softpipe only; zink's runs of these cases are measured in docs/zink.md, and "
                   "`conform --driver zink` checks the cases that concern each scene on zink\n";
      return kExitBadInput;
    } else if (std::string missing = gl::driverMissing(d); !missing.empty()) {
      std::cerr << "lightlab stability: error: --drivers " << d << ": " << missing << "\n";
      return kExitEnvironment;
    }
  std::map<std::string, DriverRun> drivers;
  for (const std::string& d : a.drivers) {
    std::cerr << "lightlab stability: " << cases.size() << " cases on " << d << "…\n";
    drivers[d] = runDriver(a, d, cases.size());
    if (!drivers[d].error.empty())
      std::cerr << "lightlab stability: " << d << ": " << drivers[d].error << "\n";
  }
  bool anyGl = false;
  for (const auto& [name, run] : drivers) anyGl = anyGl || !run.runs.empty();
  if (!a.drivers.empty() && !anyGl) {
    std::cerr << "lightlab stability: error: no GL driver could run\n";
    return kExitEnvironment;
  }

  ReportInput input;
  input.seed = a.seed;
  input.expected = expected;
  input.expectedFile = expectedFile.empty() ? "(none)" : expectedFile;
  Progress progress("stability", cases.size());
  std::cout << tableHeader() << "\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    progress.step(cases[i].name);
    auto runOf = [&](const std::string& d) -> std::optional<GlCaseRun> {
      auto it = drivers.find(d);
      if (it == drivers.end()) return std::nullopt;
      auto r = it->second.runs.find(i);
      if (r == it->second.runs.end()) return std::nullopt;
      return r->second;
    };
    input.results.push_back(
        judge(cases[i], evaluateCase(cases[i]), runOf("llvmpipe"), runOf("softpipe")));
    std::cout << tableLine(input.results.back()) << std::endl;
  }

  // Verdicts against the known list.
  const SuiteTally tally = tallySuite(input.results, expected);
  for (const CaseResult& r : input.results)
    if (r.verdict == Verdict::Deviation)
      if (auto files = writeReproduction(a, r)) input.reproductions.push_back(*files);
  std::cout << "\n";
  for (const CaseResult& r : input.results) {
    if (r.verdict != Verdict::Deviation) continue;
    std::cout << (isListed(expected, r.c->name) ? "known deviation   " : "NEW DEVIATION     ")
              << r.c->name << ": " << r.why << "\n";
    for (std::size_t k = 0; k < r.findings.size() && k < 3; ++k) {
      const Finding& f = r.findings[k];
      if (f.verdict != Verdict::Deviation) break;
      std::cout << "    " << rendererName(f.renderer) << " probe " << f.probe << " ("
                << r.c->probes[f.probe].label << ") " << channelName(f.channel) << ": GL "
                << formatNumber(f.value, 9) << ", specification " << formatNumber(f.truth, 9)
                << ", error " << formatNumber(f.error) << " > allowance " << formatNumber(f.bound)
                << "\n";
    }
  }
  for (const std::string& name : tally.noLongerHappen)
    std::cout << "no longer happens: " << name << " (listed in " << expectedFile << ")\n";
  for (const CaseResult& r : input.results)
    for (const std::string& v : r.boundViolations)
      std::cout << "BOUND VIOLATED    " << r.c->name << ": " << v << "\n";

  input.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json provenance;
  provenance["lightlab"] = versionString();
  for (const auto& [name, run] : drivers)
    provenance["gl"][name] = {
        {"GL_RENDERER", run.renderer}, {"GL_VERSION", run.version}, {"error", run.error}};
  provenance["cpu"] = cpuFeatures();
  const char* threads = std::getenv("LP_NUM_THREADS");
  provenance["LP_NUM_THREADS"] = threads ? threads : "";
  input.provenance = provenance;
  const nlohmann::json json = reportJson(input);
  std::string error =
      image::writeFileAtomic((fs::path(a.report) / "stability.json").string(), json.dump(2));
  if (error.empty())
    error = image::writeFileAtomic((fs::path(a.report) / "index.html").string(), reportHtml(input));
  if (!error.empty()) {
    std::cerr << "lightlab stability: error: " << error << "\n";
    return kExitBadInput;
  }
  std::cout << "\n" << input.results.size() << " cases:";
  for (const auto& [v, n] : tally.counts) std::cout << " " << n << " " << v;
  std::cout << "; " << tally.unexpected << " unexpected deviation(s)";
  if (tally.violations) std::cout << "; " << tally.violations << " bound violation(s)";
  std::cout << ". Report: " << (fs::path(a.report) / "index.html").string() << "\n";
  return tally.unexpected > 0 || tally.violations > 0 ? kExitFailed : kExitOk;
}

}  // namespace

Runner addStability(CLI::App& cmd) {
  auto a = std::make_shared<StabilityArgs>();
  cmd.add_option("-o,--out,-r,--report", a->report,
                 "output folder (index.html, stability.json, repro/; --report: the older name)")
      ->capture_default_str();
  cmd.add_option("--seed", a->seed, "seed of each case's random probes")->capture_default_str();
  cmd.add_option("--filter", a->filters, "only the cases whose name contains NAME (repeatable)");
  cmd.add_option("--expected", a->expected,
                 "known deviations (default: the built-in copy of tests/expected_stability.json)");
  cmd.add_flag("--no-expected", a->noExpected, "every deviation is unexpected");
  cmd.add_flag("--list", a->list, "list the cases and exit");
  cmd.add_option("--drivers", a->drivers, "GL drivers to run (default llvmpipe softpipe)")
      ->delimiter(',')
      ->check(CLI::IsMember(gl::galliumDrivers()));
  cmd.add_flag("!--no-verify", a->verifyRepro, "do not compile and run the reproductions");
  cmd.add_option("--child-driver", a->childDriver)->group("");
  cmd.add_option("--child-from", a->childFrom)->group("");
  cmd.add_option("--child-repro", a->childRepro)->group("");
  cmd.add_option("--child-probe", a->childProbe)->group("");
  cmd.add_option("--child-out", a->childOut)->group("");
  cmd.add_flag("--child-raster", a->childRaster)->group("");
  cmd.footer(
      "Exit status: 0 when every deviation found is in the known list, 1 for a deviation not in "
      "it (or a bound the reference's own float error exceeds), 2 bad input, 3 no GL.");
  return [a] { return runStability(*a); };
}

}  // namespace lightlab::app
