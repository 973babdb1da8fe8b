// lightlab stability --report DIR: the stiff and extreme cases (docs/stability.md), each on GL
// llvmpipe (feedback and probe), GL softpipe (probe) and the reference in float and double,
// against the truth (the reference in __float128); one line per case with its verdict.
//
// OSMesa reads GALLIUM_DRIVER once per process: each driver runs in a child process (this
// program again, with --child-driver), which prints one JSON line per case. A child that dies
// (GL must not terminate on any input, §2.1.1) is restarted after the case it died in, and that
// case is a deviation.
#include "common.h"
#include "scene_stability.h"

#include "gl/backend.h"
#include "image/atomic_file.h"
#include "stability/cases.h"
#include "stability/evaluate.h"
#include "stability/gl_run.h"
#include "stability/report.h"
#include "stability/verdict.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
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
using namespace stability;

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
  options.kind = gl::BackendKind::OSMesa;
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
  // softpipe crashes in feedback mode (LLVMPIPE.md): the probe level only.
  const bool feedback = info.renderer.rfind("softpipe", 0) != 0;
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

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string commonArgs(const StabilityArgs& a) {
  std::string s = " stability --seed " + std::to_string(a.seed);
  for (const std::string& f : a.filters) s += " --filter " + quote(f);
  return s;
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
    const std::string cmd = quote(selfPath()) + commonArgs(a) + " --child-driver " + driver +
                            " --child-from " + std::to_string(from) + " 2>/dev/null";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) {
      out.error = "cannot start a child process";
      return out;
    }
    std::optional<std::size_t> started;
    char* line = nullptr;
    std::size_t capacity = 0;
    ssize_t n;
    while ((n = ::getline(&line, &capacity, pipe)) > 0) {
      std::string text(line, std::size_t(n));
      if (!text.empty() && text.back() == '\n') text.pop_back();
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
    std::free(line);
    const int status = ::pclose(pipe);
    if (!out.error.empty()) return out;
    if (from >= count) break;
    if (!started) {
      out.error =
          "the " + driver + " child process gave no result (status " + std::to_string(status) + ")";
      return out;
    }
    // It died inside case `started`.
    GlCaseRun crashed;
    crashed.crashed = true;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    crashed.crash = sig ? "signal " + std::to_string(sig) : "exit status " + std::to_string(code);
    out.runs[*started] = crashed;
    from = *started + 1;
  }
  return out;
}

bool readFile(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

std::string channelName(int k) {
  static const char* names[] = {"red", "green", "blue", "alpha"};
  return k >= 0 && k < 4 ? names[k] : "colour";
}

// The reproduction of a deviation: the deciding finding's probe on its driver, in a fresh
// context (a child process), the C program compiled and run when a C compiler is there.
std::optional<ReproductionFiles> writeReproduction(const StabilityArgs& a, const CaseResult& r) {
  const Case& c = *r.c;
  std::optional<std::size_t> probe;
  std::string driver = "llvmpipe";
  const Finding* deciding = nullptr;
  bool useRaster = false;
  auto isRaster = [](Renderer x) {
    return x == Renderer::LlvmpipeRaster || x == Renderer::SoftpipeRaster;
  };
  // A triangle first (the plainest program: no id pass), then a probe point or feedback.
  auto pick = [&](bool raster) -> const Finding* {
    for (const Finding& f : r.findings)
      if (f.verdict == Verdict::Deviation && isGl(f.renderer) && f.channel >= 0 &&
          isRaster(f.renderer) == raster)
        return &f;
    return nullptr;
  };
  deciding = pick(true);
  if (!deciding) deciding = pick(false);
  if (deciding) {
    probe = deciding->probe;
    useRaster = isRaster(deciding->renderer);
    driver = deciding->renderer == Renderer::SoftpipeProbe ||
                     deciding->renderer == Renderer::SoftpipeRaster
                 ? "softpipe"
                 : "llvmpipe";
  }
  if (!probe) {
    if (c.probes.empty()) return std::nullopt;
    probe = 0;  // a refusal, a crash or a GL error: the first probe shows it
    if (r.softpipe && !r.llvmpipe) driver = "softpipe";
    if (r.llvmpipe && r.softpipe && r.why.rfind("softpipe", 0) == 0) driver = "softpipe";
  }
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
  const ProbeEvaluation& pe = r.evaluation.probes.at(*probe);
  const std::string expected = "r g b a = " + rgbaText(pe.probe.truth) + " (allowance " +
                               formatNumber(double(pe.probe.glBound[0])) + " " +
                               formatNumber(double(pe.probe.glBound[1])) + " " +
                               formatNumber(double(pe.probe.glBound[2])) + ")";
  {
    std::ofstream seed(dir / files.program, std::ios::trunc);
    seed << expected << "\n";
  }
  const std::string cmd = quote(selfPath()) + " stability --seed " + std::to_string(a.seed) +
                          " --child-repro " + quote(c.name) + " --child-probe " +
                          std::to_string(*probe) + (useRaster ? " --child-raster" : "") +
                          " --child-driver " + driver + " --child-out " +
                          quote((dir / files.program).string()) + " 2>&1";
  std::string childOutput;
  if (FILE* pipe = ::popen(cmd.c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) childOutput += buffer;
    ::pclose(pipe);
  }

  std::ostringstream readme;
  readme << "lightlab stability: case " << c.name << " (" << familyName(c.family) << ")\n\n"
         << c.what << "\nSpecification: " << c.spec << "\n\nVerdict: deviation. " << r.why
         << "\n\n";
  const Probe& p = c.probes.at(*probe);
  readme << "Probe " << *probe << " (" << p.label << "): eye-space position (" << p.position.x
         << ", " << p.position.y << ", " << p.position.z << "), normal (" << p.normal.x << ", "
         << p.normal.y << ", " << p.normal.z << ")" << (p.back ? ", back face" : "") << "\n";
  readme << "The specification's value (the reference in __float128):\n  "
         << rgbaText(pe.probe.truth)
         << "\nIts allowance (10^-5 per operation through the condition numbers):\n  "
         << formatNumber(double(pe.probe.glBound[0])) << " "
         << formatNumber(double(pe.probe.glBound[1])) << " "
         << formatNumber(double(pe.probe.glBound[2])) << " "
         << formatNumber(double(pe.probe.glBound[3])) << "\n";
  if (deciding)
    readme << "GL (" << rendererName(deciding->renderer) << "), " << channelName(deciding->channel)
           << ": " << deciding->value << " against " << deciding->truth << ": error "
           << formatNumber(deciding->error) << " > allowance " << formatNumber(deciding->bound)
           << "\n";
  readme
      << "\nFiles:\n  scene.toml  the case's state as a scene (lights in eye space; the probe in "
         "a comment)\n  repro.c     the genuine GL calls lightlab issued for this probe, on a "
         "fresh OSMesa context, 1x1 float buffer; it prints the pixel\n\n"
      << "Build and run:\n  cc repro.c -o repro -lOSMesa -lm && GALLIUM_DRIVER=" << driver
      << " ./repro out.ppm out.pfm\n\nChild output when it was recorded:\n  " << childOutput;

  // Compile and run it (the reproduction is checked, not assumed).
  if (a.verifyRepro && std::system("command -v cc >/dev/null 2>&1") == 0) {
    const std::string build = "cd " + quote(dir.string()) +
                              " && cc -O0 -w repro.c -o repro -lOSMesa -lm >build.log 2>&1 && "
                              "GALLIUM_DRIVER=" +
                              driver + " ./repro out.ppm out.pfm 2>/dev/null";
    std::string ran;
    if (FILE* pipe = ::popen(build.c_str(), "r")) {
      char buffer[512];
      while (std::fgets(buffer, sizeof buffer, pipe)) ran += buffer;
      const int status = ::pclose(pipe);
      files.verified = status == 0 ? "compiled and run: " + ran : "the program failed: " + ran;
    }
    while (!files.verified.empty() && files.verified.back() == '\n') files.verified.pop_back();
    for (char& ch : files.verified)
      if (ch == '\n') ch = ';';
  } else {
    files.verified = "not compiled (no C compiler, or --no-verify)";
  }
  readme << "\nVerified here: " << files.verified << "\n";
  {
    std::ofstream out(dir / files.readme, std::ios::trunc);
    out << readme.str();
  }
  {
    std::ofstream out(dir / files.scene, std::ios::trunc);
    out << sceneToml(c, *probe,
                     "lightlab stability case " + c.name + ": " + c.what + "\n" + r.why +
                         "\nSpecification: " + c.spec + "\nExpected at the probe: " + expected);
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
    if (!readFile(expectedFile, text)) {
      std::cerr << "lightlab stability: error: --expected " << expectedFile << ": cannot read\n";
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
    std::cerr << "lightlab stability: error: --report " << a.report << ": " << ec.message() << "\n";
    return kExitBadInput;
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
  int unexpected = 0, violations = 0;
  std::map<std::string, int> counts;
  for (const CaseResult& r : input.results) {
    ++counts[verdictName(r.verdict)];
    violations += int(r.boundViolations.size());
    if (r.verdict != Verdict::Deviation) continue;
    bool listed = false;
    for (const ExpectedDeviation& e : expected) listed = listed || e.caseName == r.c->name;
    if (!listed) ++unexpected;
    if (auto files = writeReproduction(a, r)) input.reproductions.push_back(*files);
  }
  std::cout << "\n";
  for (const CaseResult& r : input.results) {
    if (r.verdict != Verdict::Deviation) continue;
    bool listed = false;
    for (const ExpectedDeviation& e : expected) listed = listed || e.caseName == r.c->name;
    std::cout << (listed ? "known deviation   " : "NEW DEVIATION     ") << r.c->name << ": "
              << r.why << "\n";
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
  for (const ExpectedDeviation& e : expected) {
    bool found = false, present = false;
    for (const CaseResult& r : input.results) {
      if (r.c->name != e.caseName) continue;
      present = true;
      found = r.verdict == Verdict::Deviation;
    }
    if (present && !found)
      std::cout << "no longer happens: " << e.caseName << " (listed in " << expectedFile << ")\n";
  }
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
  for (const auto& [v, n] : counts) std::cout << " " << n << " " << v;
  std::cout << "; " << unexpected << " unexpected deviation(s)";
  if (violations) std::cout << "; " << violations << " bound violation(s)";
  std::cout << ". Report: " << (fs::path(a.report) / "index.html").string() << "\n";
  return unexpected > 0 || violations > 0 ? kExitFailed : kExitOk;
}

}  // namespace

Runner addStability(CLI::App& cmd) {
  auto a = std::make_shared<StabilityArgs>();
  cmd.add_option("--report", a->report, "output folder (index.html, stability.json, repro/)")
      ->capture_default_str();
  cmd.add_option("--seed", a->seed, "seed of each case's random probes")->capture_default_str();
  cmd.add_option("--filter", a->filters, "only the cases whose name contains NAME (repeatable)");
  cmd.add_option("--expected", a->expected,
                 "known deviations (default: tests/expected_stability.json when found)");
  cmd.add_flag("--no-expected", a->noExpected, "every deviation is unexpected");
  cmd.add_flag("--list", a->list, "list the cases and exit");
  cmd.add_option("--drivers", a->drivers, "GL drivers to run (default llvmpipe softpipe)")
      ->delimiter(',');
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
