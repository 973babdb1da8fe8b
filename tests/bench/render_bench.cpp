// The reference's fast path against llvmpipe, in the same process, on the same scene, frame
// after frame interleaved (GL, reference, GL, reference…), so that a machine shared with other
// work slows both alike; the counters give each side's mean and the ratio reference / GL.
//   Pair/<scene>/<size>         every GL-drawable gallery scene at 256², 1024², 2048²
//   Reference/watt-kd-ks/<size> the fast path alone (to profile it), 256² and 1024²
//   Path/<scene>/<size>         the fast path against the scalar path (both the reference)
//   Scaling/triangles/<n>       4×4 sphere grid at 1024², 2 thousand to 2 million triangles
//   Scaling/pixels/<side>       watt-kd-ks (147,456 triangles) at 256² to 4096²
//   Submission/<scene>/1024     llvmpipe from client arrays (first) against buffer objects
// Wall-clock time: each side uses every core (llvmpipe's LP_NUM_THREADS default, the
// reference's threads = 0). Frames reuse their buffers (renderInto, the OSMesa buffer).
#include "bench_common.h"

#include "reference/renderer.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>

namespace lightlab::bench {
namespace {

struct Sides {
  double first = 0, second = 0;        // seconds, summed over frames
  double firstCpu = 0, secondCpu = 0;  // CPU seconds of every thread, summed
  double firstMin = 1e30, secondMin = 1e30;
  int frames = 0;
};

void report(benchmark::State& state, const Sides& s, const char* first, const char* second) {
  const double n = s.frames > 0 ? s.frames : 1;
  state.counters[std::string(first) + "_ms"] = 1e3 * s.first / n;
  state.counters[std::string(second) + "_ms"] = 1e3 * s.second / n;
  state.counters["ratio"] = s.first > 0 ? s.second / s.first : 0;  // second / first, means
  state.counters["ratio_min"] = s.firstMin > 0 ? s.secondMin / s.firstMin : 0;
  state.counters[std::string(first) + "_cpu_ms"] = 1e3 * s.firstCpu / n;
  state.counters[std::string(second) + "_cpu_ms"] = 1e3 * s.secondCpu / n;
  state.counters["ratio_cpu"] = s.firstCpu > 0 ? s.secondCpu / s.firstCpu : 0;
}

// Runs first() then second() once an iteration, each timed (wall and CPU), the iteration's
// time being both.
template <class First, class Second>
Sides interleave(benchmark::State& state, First&& first, Second&& second) {
  Sides s;
  for (auto _ : state) {
    const double c0 = cpuNow(), t0 = now();
    first();
    const double c1 = cpuNow(), t1 = now();
    second();
    const double c2 = cpuNow(), t2 = now();
    s.firstCpu += c1 - c0;
    s.secondCpu += c2 - c1;
    s.first += t1 - t0;
    s.second += t2 - t1;
    s.firstMin = std::min(s.firstMin, t1 - t0);
    s.secondMin = std::min(s.secondMin, t2 - t1);
    ++s.frames;
    state.SetIterationTime(t2 - t0);
  }
  return s;
}

// GL (first) against the reference's fast path (second).
void pair(benchmark::State& state, const scene::Scene& scene, int size, bool fast = true) {
  const scene::PreparedScene prepared = scene::prepare(scene, size, size);
  GlFrame gl(scene, prepared);
  reference::RenderOptions options;
  options.path = fast ? reference::RenderPath::Fast : reference::RenderPath::Scalar;
  // What `compare` needs and GL gives: the image, and the coverage (the object buffer).
  options.buffers = reference::RenderBuffers::imageAndCoverage();
  reference::RenderOutput<float> out;
  gl.draw();  // llvmpipe compiles its shaders on the first frame: not timed
  reference::renderInto<float>(scene, prepared, options, out);
  if (!out.error.empty()) {
    state.SkipWithError(out.error.c_str());
    return;
  }
  const Sides s = interleave(
      state, [&] { gl.draw(); },
      [&] {
        reference::renderInto<float>(scene, prepared, options, out);
        benchmark::DoNotOptimize(out.color.pixels.data());
      });
  report(state, s, "gl", "reference");
  const double triangles = double(triangleCount(prepared));
  state.counters["triangles"] = triangles;
  state.counters["fragments"] = double(out.fragments);
  state.counters["ref_ns_per_triangle"] = 1e9 * s.second / s.frames / triangles;
  state.counters["ref_ns_per_pixel"] = 1e9 * s.second / s.frames / (double(size) * size);
  state.counters["gl_ns_per_triangle"] = 1e9 * s.first / s.frames / triangles;
}

// The reference's fast path alone, frame after frame (for profiling it without llvmpipe:
// perf record ./lightlab_render_bench --benchmark_filter=Reference/watt-kd-ks/1024).
void referenceOnly(benchmark::State& state, const scene::Scene& scene, int size) {
  const scene::PreparedScene prepared = scene::prepare(scene, size, size);
  reference::RenderOptions options;
  options.buffers = reference::RenderBuffers::imageAndCoverage();
  reference::RenderOutput<float> out;
  reference::renderInto<float>(scene, prepared, options, out);
  if (!out.error.empty()) {
    state.SkipWithError(out.error.c_str());
    return;
  }
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = cpuNow(), t0 = now();
    reference::renderInto<float>(scene, prepared, options, out);
    const double t1 = now();
    cpu += cpuNow() - c0;
    benchmark::DoNotOptimize(out.color.pixels.data());
    state.SetIterationTime(t1 - t0);
  }
  state.counters["reference_cpu_ms"] = 1e3 * cpu / double(state.iterations());
}

// GL from client arrays (first) against the same frame from buffer objects (second), each in
// its own context: what keeping the meshes in GL saves a frame.
void submission(benchmark::State& state, const scene::Scene& scene, int size) {
  const scene::PreparedScene prepared = scene::prepare(scene, size, size);
  GlFrame client(scene, prepared, false, false), buffers(scene, prepared, false, true);
  client.draw();  // shaders compiled, buffers filled: not timed
  buffers.draw();
  const Sides s = interleave(
      state, [&] { client.draw(); }, [&] { buffers.draw(); });
  if (client.pixels() != buffers.pixels()) state.SkipWithError("the two submissions differ");
  report(state, s, "client", "buffers");
}

// The scalar path (first) against the fast path (second).
void paths(benchmark::State& state, const scene::Scene& scene, int size) {
  const scene::PreparedScene prepared = scene::prepare(scene, size, size);
  reference::RenderOptions scalar, fast;
  scalar.path = reference::RenderPath::Scalar;
  reference::RenderOutput<float> a, b;
  reference::renderInto<float>(scene, prepared, scalar, a);
  reference::renderInto<float>(scene, prepared, fast, b);
  const Sides s = interleave(
      state, [&] { reference::renderInto<float>(scene, prepared, scalar, a); },
      [&] { reference::renderInto<float>(scene, prepared, fast, b); });
  if (a.color.pixels != b.color.pixels) state.SkipWithError("the paths differ");
  report(state, s, "scalar", "fast");
}

void registerAll() {
  static const std::vector<scene::Scene> scenes = gallery();
  for (const scene::Scene& s : scenes) {
    if (!scene::glRefusals(s).empty()) continue;  // target = "reference": GL refuses it
    for (int size : {256, 1024, 2048}) {
      benchmark::RegisterBenchmark(("Pair/" + s.name + "/" + std::to_string(size)).c_str(),
                                   [&s, size](benchmark::State& st) { pair(st, s, size); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0);
    }
  }
  for (int size : {256, 1024}) {
    const scene::Scene& s = galleryScene("watt-kd-ks");
    benchmark::RegisterBenchmark(("Reference/watt-kd-ks/" + std::to_string(size)).c_str(),
                                 [&s, size](benchmark::State& st) { referenceOnly(st, s, size); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
  }
  for (const char* name : {"watt-kd-ks", "watt-ks-n", "eight-lights", "lambert-kd"}) {
    const scene::Scene& s = galleryScene(name);
    benchmark::RegisterBenchmark((std::string("Submission/") + name + "/1024").c_str(),
                                 [&s](benchmark::State& st) { submission(st, s, 1024); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
  }
  for (const char* name : {"watt-kd-ks", "shading-phong", "spot", "eight-lights"}) {
    const scene::Scene& s = galleryScene(name);
    benchmark::RegisterBenchmark((std::string("Path/") + name + "/1024").c_str(),
                                 [&s](benchmark::State& st) { paths(st, s, 1024); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
  }
  // 16 spheres of 2·S·(T−1) triangles: 2,048 … 2,048,000.
  static const std::map<int, std::pair<int, int>> grids = {
      {2048, {16, 5}}, {20480, {40, 17}}, {204800, {160, 41}}, {2048000, {400, 161}}};
  static std::map<int, scene::Scene> gridScenes;
  for (const auto& [triangles, st] : grids) {
    gridScenes.emplace(triangles, sphereGrid(st.first, st.second));
    const scene::Scene& s = gridScenes.at(triangles);
    benchmark::RegisterBenchmark(("Scaling/triangles/" + std::to_string(triangles)).c_str(),
                                 [&s](benchmark::State& state) { pair(state, s, 1024); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
  }
  const scene::Scene& watt = galleryScene("watt-kd-ks");
  for (int side : {256, 512, 1024, 2048, 4096}) {
    benchmark::RegisterBenchmark(
        ("Scaling/pixels/" + std::to_string(side)).c_str(),
        [&watt, side](benchmark::State& state) { pair(state, watt, side); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(1.0);
  }
}

}  // namespace
}  // namespace lightlab::bench

int main(int argc, char** argv) {
  ::setenv("GALLIUM_DRIVER", "llvmpipe", 0);  // OSMesa reads it once, at the first context
  lightlab::bench::registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
