// The vertex-lighting stage alone: every vertex of a gallery scene lit by
//   generic     Lighting<float>::shadeGeneric, every term, the light's kind decided per vertex
//   scalar      Lighting<float>::shade, per-light kernels specialized on the key (function
//               pointers chosen once per object), one vertex at a time
//   batch       BatchLighting (reference/fast_lighting.h), the same kernels compiled for
//               structure-of-arrays batches of 8, AVX2 + FMA
//   batch_base  the same source built for baseline x86-64
// interleaved in each iteration, on the scenes whose objects each have one directional light.
// Time is the calling thread's CPU time (one thread: preemption by other work on the machine
// is not counted). Counters: ns per vertex of each, and generic / each ratio.
#include "bench_common.h"

#include "reference/fast_lighting.h"
#include "reference/lighting.h"
#include "reference/transform.h"

#include <benchmark/benchmark.h>

#include <memory>

namespace lightlab::bench {
namespace {

double threadCpu() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct ObjectPoints {
  std::unique_ptr<reference::Lighting<float>> lighting;
  std::unique_ptr<reference::BatchLighting> batch, baseline;
  std::vector<float> px, py, pz, pw, nx, ny, nz;
  bool twoSide = false;
};

// Every object's vertices in eye space, as the renderer hands them to the lighting.
std::vector<ObjectPoints> pointsOf(const scene::Scene& s, const scene::PreparedScene& p) {
  std::vector<ObjectPoints> objects;
  for (std::size_t o = 0; o < p.objects.size(); ++o) {
    const scene::Mesh& mesh = *p.objects[o].mesh;
    ObjectPoints op;
    op.lighting = std::make_unique<reference::Lighting<float>>(
        reference::makeSetup<float>(s, p, o));
    op.batch = std::make_unique<reference::BatchLighting>(*op.lighting, true);
    op.baseline = std::make_unique<reference::BatchLighting>(*op.lighting, false);
    op.twoSide = s.model.twoSide;
    const auto normals =
        reference::makeNormalTransform<float>(p.objects[o].eyeFromObject, s.render.normalize);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      const glm::vec4 e = reference::eyePosition<float>(p.objects[o].eyeFromObject, mesh.positions[i]);
      const glm::vec3 n = reference::eyeNormal(normals, mesh.normals[i]);
      op.px.push_back(e.x);
      op.py.push_back(e.y);
      op.pz.push_back(e.z);
      op.pw.push_back(e.w);
      op.nx.push_back(n.x);
      op.ny.push_back(n.y);
      op.nz.push_back(n.z);
    }
    objects.push_back(std::move(op));
  }
  return objects;
}

// One directional light (not a spot) on every object, and at least one object.
bool oneDirectionalLight(const scene::Scene& s) {
  if (s.objects.empty() || !scene::glRefusals(s).empty()) return false;
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    const scene::LightingKey k = s.key(o);
    int lights = 0;
    for (const scene::LightKey& l : k.lights) {
      if (!l.enabled) continue;
      ++lights;
      if (l.positional || l.spot) return false;
    }
    if (lights != 1) return false;
  }
  return true;
}

void lightingStage(benchmark::State& state, const scene::Scene& s) {
  const scene::PreparedScene p = scene::prepare(s);
  std::vector<ObjectPoints> objects = pointsOf(s, p);
  std::size_t vertices = 0;
  for (const auto& o : objects) vertices += o.px.size() * (o.twoSide ? 2 : 1);
  std::vector<float> out;
  for (const auto& o : objects) out.resize(std::max(out.size(), o.px.size() * 8));
  double generic = 0, scalar = 0, batch = 0, baseline = 0;
  float sink = 0;
  auto each = [&](auto&& f) {
    for (const ObjectPoints& o : objects)
      for (int side = 0; side < (o.twoSide ? 2 : 1); ++side) f(o, side == 1);
  };
  auto perVertex = [&](bool specialized) {
    each([&](const ObjectPoints& o, bool back) {
      for (std::size_t i = 0; i < o.px.size(); ++i) {
        const glm::vec4 position(o.px[i], o.py[i], o.pz[i], o.pw[i]);
        const glm::vec3 normal(o.nx[i], o.ny[i], o.nz[i]);
        const reference::LitColor<float> c = specialized
                                                 ? o.lighting->shade(position, normal, back)
                                                 : o.lighting->shadeGeneric(position, normal, back);
        sink += c.primary.x;
      }
    });
  };
  auto batched = [&](bool vectorized) {
    each([&](const ObjectPoints& o, bool back) {
      const reference::BatchLighting& b = vectorized ? *o.batch : *o.baseline;
      b.shade(o.px.data(), o.py.data(), o.pz.data(), o.pw.data(), o.nx.data(), o.ny.data(),
              o.nz.data(), o.px.size(), back, out.data(), 8);
      sink += out[0];
    });
  };
  for (auto _ : state) {
    const double t0 = threadCpu();
    perVertex(false);
    const double t1 = threadCpu();
    perVertex(true);
    const double t2 = threadCpu();
    batched(true);
    const double t3 = threadCpu();
    batched(false);
    const double t4 = threadCpu();
    generic += t1 - t0;
    scalar += t2 - t1;
    batch += t3 - t2;
    baseline += t4 - t3;
    state.SetIterationTime(t4 - t0);
  }
  benchmark::DoNotOptimize(sink);
  const double n = double(state.iterations()) * double(vertices);
  state.counters["vertices"] = double(vertices);
  state.counters["generic_ns"] = 1e9 * generic / n;
  state.counters["scalar_ns"] = 1e9 * scalar / n;
  state.counters["batch_ns"] = 1e9 * batch / n;
  state.counters["batch_base_ns"] = 1e9 * baseline / n;
  state.counters["generic_over_batch"] = generic / batch;
  state.counters["generic_over_scalar"] = generic / scalar;
  state.counters["generic_over_batch_base"] = generic / baseline;
}

void registerAll() {
  static const std::vector<scene::Scene> scenes = gallery();
  for (const scene::Scene& s : scenes) {
    if (!oneDirectionalLight(s)) continue;
    benchmark::RegisterBenchmark(("Lighting/" + s.name).c_str(),
                                 [&s](benchmark::State& st) { lightingStage(st, s); })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  }
}

}  // namespace
}  // namespace lightlab::bench

int main(int argc, char** argv) {
  lightlab::bench::registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
