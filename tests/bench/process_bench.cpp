// Whole processes of the built `lightlab` (this build's app/lightlab), timed from outside:
//   Process/compare_peak_memory   `compare watt-kd-ks --size 4096x4096`: the child's peak
//                                 resident set (wait4's ru_maxrss), against 6 float RGBA images
//                                 of 4096² (6 · 256 MiB = 1.5 GiB, about 1.6 GB)
//   Process/render_vs_trace/png   `lightlab render watt-kd-ks --size 1024x1024 -o x.png`
//                                 against the compiled `lightlab trace watt-kd-ks --size
//                                 1024x1024 --rgba8` program, interleaved
//   Process/render_vs_trace/exr   `render -o x.exr` against the float trace program
//   Process/conform               `lightlab conform --expected tests/expected_deviations.json`
//                                 over the whole gallery, once
// Wall-clock seconds of each child, start to exit.
#include "bench_common.h"

#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

extern char** environ;

namespace lightlab::bench {
namespace {

namespace fs = std::filesystem;

const std::string kLightlab = LIGHTLAB_BINARY_DIR "/app/lightlab";

struct Child {
  int exitCode = -1;
  double seconds = 0;
  double peakMiB = 0;  // ru_maxrss
};

// Runs argv with stdout to `out` (default /dev/null), stderr to /dev/null.
Child run(const std::vector<std::string>& argv, const std::string& out = "/dev/null") {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  Child c;
  pid_t pid = 0;
  const double t0 = now();
  if (posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    return c;
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  c.seconds = now() - t0;
  posix_spawn_file_actions_destroy(&actions);
  c.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  c.peakMiB = double(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  return c;
}

fs::path workDir() {
  const fs::path d = fs::temp_directory_path() / ("lightlab-bench-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void comparePeakMemory(benchmark::State& state) {
  const fs::path dir = workDir();
  Child c;
  for (auto _ : state) {
    c = run({kLightlab, "compare", "watt-kd-ks", "--size", "4096x4096", "--out",
             (dir / "compare").string()});
    state.SetIterationTime(c.seconds);
  }
  fs::remove_all(dir);
  if (c.exitCode != 0 && c.exitCode != 1) state.SkipWithError("compare did not run");
  const double imageMiB = 4096.0 * 4096.0 * 16.0 / (1024.0 * 1024.0);  // one float RGBA image
  state.counters["peak_MiB"] = c.peakMiB;
  state.counters["peak_in_images"] = c.peakMiB / imageMiB;  // target: at most 6
  state.counters["exit"] = c.exitCode;
}

void renderVsTrace(benchmark::State& state, bool png) {
  const fs::path dir = workDir();
  const fs::path source = dir / "trace.c", program = dir / "trace";
  // Issue 5's size, on both sides (the scene's own is 512²).
  std::vector<std::string> trace = {kLightlab, "trace", "watt-kd-ks", "--size", "1024x1024",
                                    "-o", source.string()};
  if (png) trace.push_back("--rgba8");
  if (run(trace).exitCode != 0 ||
      run({"cc", "-O2", source.string(), "-o", program.string(), "-lOSMesa", "-lm"}).exitCode != 0) {
    state.SkipWithError("lightlab trace or cc failed");
    fs::remove_all(dir);
    return;
  }
  const std::string image = (dir / (png ? "x.png" : "x.exr")).string();
  double render = 0, compiled = 0;
  for (auto _ : state) {
    const Child a = run({kLightlab, "render", "watt-kd-ks", "--size", "1024x1024", "-o", image});
    const Child b = png ? run({program.string(), (dir / "x.ppm").string()})
                        : run({program.string(), (dir / "x.ppm").string(),
                               (dir / "x.pfm").string()});
    if (a.exitCode != 0 || b.exitCode != 0) {
      state.SkipWithError("a child failed");
      break;
    }
    render += a.seconds;
    compiled += b.seconds;
    state.SetIterationTime(a.seconds + b.seconds);
  }
  fs::remove_all(dir);
  const double n = double(state.iterations());
  state.counters["render_ms"] = 1e3 * render / n;
  state.counters["trace_program_ms"] = 1e3 * compiled / n;
  state.counters["ratio"] = compiled > 0 ? render / compiled : 0;  // target: at most 1.2
}

void conform(benchmark::State& state) {
  const fs::path dir = workDir();
  Child c;
  for (auto _ : state) {
    c = run({kLightlab, "conform", "--report", (dir / "conform").string(), "--expected",
             LIGHTLAB_SOURCE_DIR "/tests/expected_deviations.json"});
    state.SetIterationTime(c.seconds);
  }
  fs::remove_all(dir);
  state.counters["seconds"] = c.seconds;  // target: at most 60
  state.counters["exit"] = c.exitCode;
  state.counters["peak_MiB"] = c.peakMiB;
}

}  // namespace
}  // namespace lightlab::bench

int main(int argc, char** argv) {
  using namespace lightlab::bench;
  benchmark::RegisterBenchmark("Process/compare_peak_memory", comparePeakMemory)
      ->UseManualTime()
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  benchmark::RegisterBenchmark("Process/render_vs_trace/png",
                               [](benchmark::State& s) { renderVsTrace(s, true); })
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond)
      ->Iterations(8);
  benchmark::RegisterBenchmark("Process/render_vs_trace/exr",
                               [](benchmark::State& s) { renderVsTrace(s, false); })
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond)
      ->Iterations(8);
  benchmark::RegisterBenchmark("Process/conform", conform)
      ->UseManualTime()
      ->Unit(benchmark::kSecond)
      ->Iterations(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
