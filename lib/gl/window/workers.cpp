#include "gl/window/workers.h"

#include "scene/load.h"

#include <chrono>

namespace lightlab::window {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

GlResult renderGlJob(gl::SceneContext& context, const GlJob& job) {
  GlResult result;
  result.revision = job.revision;
  const auto start = Clock::now();
  result.refusals = scene::glRefusals(job.scene);
  if (!result.refusals.empty()) return result;
  const scene::PreparedScene prepared = scene::prepare(job.scene);
  result.prepareMs = msSince(start);
  result.frame = context.render(job.scene, prepared, job.request);
  result.totalMs = msSince(start);
  return result;
}

ReferenceResult renderReferenceJob(const ReferenceJob& job) {
  ReferenceResult result;
  result.revision = job.revision;
  result.scene = job.scene;
  const auto start = Clock::now();
  auto prepared = std::make_shared<scene::PreparedScene>(scene::prepare(job.scene));
  result.output = std::make_shared<reference::RenderOutput<float>>(
      reference::render<float>(job.scene, *prepared, job.options));
  result.prepared = std::move(prepared);
  result.totalMs = msSince(start);
  return result;
}

}  // namespace lightlab::window
