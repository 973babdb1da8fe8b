// lightlab report --out DIR: gallery, conform, study and stability, each a child process of this
// program writing its own sub-report (DIR/<stage>/), then DIR/index.html, a front page built from
// the JSON the children wrote: the verdicts at a glance, each linked to its sub-report.
//
// Children, not calls: OSMesa picks its Gallium driver once per process, and each command sets
// the process up (driver, LP_NUM_THREADS, signal cleanup) for itself.
#include "common.h"
#include "process.h"

#include "builtin_scenes.h"
#include "compare/report.h"
#include "image/atomic_file.h"
#include "verify/front_page.h"
#include "verify/stability/cases.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace lightlab::app {
namespace {

namespace fs = std::filesystem;
using compare::htmlEscape;
using nlohmann::json;

const std::vector<std::string> kStages{"gallery", "conform", "study", "stability"};

struct ReportArgs {
  std::string out = "report";
  bool quick = false;
  std::vector<std::string> skip;
  std::string expected, stabilityExpected;
};

using verify::report::ConformSummary;
using verify::report::conformSummary;
using verify::report::outcome;
using verify::report::StabilitySummary;
using verify::report::stabilitySummary;
using verify::report::Stage;

using compare::formatNumber;
using compare::formatSeconds;

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char b[64];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return b;
}

// Runs this program with `args`: stdout to a log file, stderr passed through — as is when it is
// a terminal (the child's progress bars), else through a pipe that also keeps it for the page.
void runStage(Stage& st, const fs::path& out) {
  const fs::path logs = out / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  st.stdoutLog = "logs/" + st.name + ".stdout.txt";
  ChildOptions child;
  const std::string self = selfPath();
  child.argv = {self.empty() ? std::string("lightlab") : self};
  child.argv.insert(child.argv.end(), st.args.begin(), st.args.end());
  child.out = ChildStream::File;
  child.outFile = (out / st.stdoutLog).string();
  std::ofstream stderrLog;
  if (::isatty(2) == 0) {
    st.stderrLog = "logs/" + st.name + ".stderr.txt";
    stderrLog.open(out / st.stderrLog, std::ios::binary | std::ios::trunc);
    if (!stderrLog) {
      st.startError = "cannot capture its stderr: " + (out / st.stderrLog).string() + ": " +
                      std::strerror(errno);
      return;
    }
    child.err = ChildStream::Capture;
    child.onStderr = [&](std::string_view chunk) {
      // Best effort: a full disk must not stop the stage; its report says what it wrote.
      [[maybe_unused]] const ssize_t w = ::write(2, chunk.data(), chunk.size());
      stderrLog.write(chunk.data(), std::streamsize(chunk.size()));
      stderrLog.flush();
      st.stderrTail.append(chunk);
      if (st.stderrTail.size() > 8192) st.stderrTail.erase(0, st.stderrTail.size() - 4096);
    };
  }
  const auto start = std::chrono::steady_clock::now();
  // While it runs, a SIGTERM to this process reaches the stage too (process.h).
  const ChildResult ran = self.empty() ? ChildResult{} : runProcess(child);
  if (!ran.started) {
    st.startError = self.empty() ? "cannot start lightlab: " + std::string(std::strerror(ENOENT))
                                 : ran.startError;
    return;
  }
  st.started = true;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (ran.signal == 0) st.exitCode = ran.exitCode;
  st.signal = ran.signal;
}

std::vector<std::string> galleryNames() {
  std::vector<std::string> names;
  for (const BuiltinScene& b : builtinScenes()) names.push_back(b.name);
  return names;
}

// What the start line says the stage will do ("28 scenes"): counted here, cheaply.
std::string stageScope(const std::string& name) {
  if (name == "gallery") return std::to_string(builtinScenes().size()) + " scenes";
  if (name == "stability")
    return std::to_string(verify::stability::stabilityCases().size()) + " cases";
  std::size_t gl = 0;
  if (auto all = loadGallery())
    for (const auto& s : *all) gl += scene::glRefusals(s).empty();
  if (name == "conform") return std::to_string(gl) + " scenes";
  return std::to_string(builtinScenes().size()) + " scenes and the shading study";
}

int runReport(const ReportArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const std::string date = utcNow();
  const std::string expected =
      a.expected.empty() ? builtinListName("expected_deviations.json") : a.expected;
  const std::string stabilityExpected =
      a.stabilityExpected.empty() ? defaultStabilityExpectedFile() : a.stabilityExpected;
  for (const std::string* f : {&expected, &stabilityExpected}) {  // before an hour of work
    std::string text, error;
    if (!readListText(*f, text, error)) {
      std::cerr << "lightlab report: error: " << *f << ": " << error << "\n";
      return kExitBadInput;
    }
  }
  const fs::path out = a.out;
  std::error_code ec;
  fs::create_directories(out / "logs", ec);
  if (ec || !fs::is_directory(out)) {
    std::cerr << "lightlab report: error: --out " << a.out << ": cannot create the directory ("
              << ec.message() << ")\n";
    return kExitBadInput;
  }

  std::vector<Stage> stages;
  for (const std::string& name : kStages) {
    Stage st;
    st.name = name;
    st.skipped = std::find(a.skip.begin(), a.skip.end(), name) != a.skip.end();
    const std::string dir = (out / name).string();
    if (name == "gallery") {
      st.args = {"gallery", "--out", dir};
      if (a.quick) st.args.insert(st.args.end(), {"--size", "128x128"});
    } else if (name == "conform") {
      st.args = {"conform", "--out", dir};
      st.jsonFile = "conform.json";
      if (!expected.empty()) st.args.insert(st.args.end(), {"--expected", expected});
      if (!stabilityExpected.empty())  // the stability cases each scene's page shows
        st.args.insert(st.args.end(), {"--stability-expected", stabilityExpected});
      if (a.quick) st.args.insert(st.args.end(), {"--size", "128x128"});
    } else if (name == "study") {
      st.args = {"study", "--out", dir};
      st.jsonFile = "study.json";
      if (a.quick)
        st.args.insert(st.args.end(), {"--size", "128x128", "--no-softpipe", "--runs", "1",
                                       "--slices", "8,16,32", "--shading-size", "64"});
    } else {
      st.args = {"stability", "--out", dir};
      st.jsonFile = "stability.json";
      if (!stabilityExpected.empty())
        st.args.insert(st.args.end(), {"--expected", stabilityExpected});
    }
    std::vector<std::string> words{"lightlab"};
    words.insert(words.end(), st.args.begin(), st.args.end());
    st.command = commandLine(words);
    stages.push_back(std::move(st));
  }

  const std::size_t n = stages.size();
  for (std::size_t i = 0; i < n; ++i) {
    Stage& st = stages[i];
    const std::string tag = "[" + std::to_string(i + 1) + "/" + std::to_string(n) + "] " + st.name;
    if (st.skipped) {
      std::cerr << tag << ": skipped\n";
      continue;
    }
    std::cerr << tag << ": " << stageScope(st.name) << " …\n";
    const fs::path dir = out / st.name;
    const auto jsonBefore =
        st.jsonFile.empty() ? std::nullopt : verify::report::modified(dir / st.jsonFile);
    const auto indexBefore = verify::report::modified(dir / "index.html");
    runStage(st, out);
    if (st.started) verify::report::readStageJson(st, dir, jsonBefore, indexBefore);
    std::string result = outcome(st);
    if (st.name == "conform" && st.data) {
      const ConformSummary s = conformSummary(*st.data);
      result += ", " + std::to_string(s.pass) + " pass, " + std::to_string(s.failExpected) +
                " known deviation(s), " + std::to_string(s.failUnexplained) + " unexplained";
    } else if (st.name == "stability" && st.data) {
      const StabilitySummary s = stabilitySummary(*st.data);
      result += ", " + std::to_string(s.deviations.size()) + " deviation(s), " +
                std::to_string(s.unexpected) + " unexpected";
    }
    std::cerr << tag << ": " << result << " — " << formatSeconds(st.seconds) << "\n";
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const fs::path index = out / "index.html";
  if (std::string e = image::writeFileAtomic(
          index.string(),
          verify::report::frontPage(stages, a.quick, total, date, a.out, galleryNames()));
      !e.empty()) {
    std::cerr << "lightlab report: error: " << e << "\n";
    return kExitBadInput;
  }
  // The most telling failure decides: no GL at all, then bad input, then findings.
  int code = kExitOk;
  for (const Stage& st : stages) {
    if (st.skipped) continue;
    int c = !st.started || st.signal ? kExitFailed : st.exitCode;
    if (c == kExitOk && !st.dataProblem.empty()) c = kExitFailed;
    if (c != kExitOk && c != kExitBadInput && c != kExitEnvironment) c = kExitFailed;
    const auto rank = [](int x) {
      return x == kExitEnvironment ? 3 : x == kExitBadInput ? 2 : x == kExitFailed ? 1 : 0;
    };
    if (rank(c) > rank(code)) code = c;
  }
  std::cerr << "report: " << formatSeconds(total) << ", "
            << (code == kExitOk ? "nothing unexpected" : "something failed (see the page)") << " → "
            << index.string() << "\n";
  std::cout << index.string() << "\n";
  return code;
}

}  // namespace

Runner addReport(CLI::App& cmd) {
  auto a = std::make_shared<ReportArgs>();
  cmd.footer(
      "Runs gallery, conform, study and stability as child processes into DIR/<stage>/ and "
      "writes DIR/index.html, a front page of their verdicts.\nExit status: 0 every stage "
      "succeeded with nothing unexpected; 1 a stage failed or found an unexpected deviation "
      "(the page says which); 2 bad usage or input; 3 environment (no GL).");
  cmd.add_option("-o,--out", a->out, "output directory")->capture_default_str();
  cmd.add_flag("--quick", a->quick,
               "small sizes and fewer runs (gallery/conform/study at 128x128, study without "
               "softpipe, one run, slices 8,16,32); stability is run whole");
  cmd.add_option("--skip", a->skip, "leave out a stage (repeatable)")
      ->check(CLI::IsMember(kStages))
      ->delimiter(',');
  cmd.add_option("--expected", a->expected,
                 "known GL deviations for conform (default: the built-in copy of "
                 "tests/expected_deviations.json)");
  cmd.add_option("--stability-expected", a->stabilityExpected,
                 "known deviations for stability (default: the built-in copy of "
                 "tests/expected_stability.json)");
  return [a] { return runReport(*a); };
}

}  // namespace lightlab::app
