#include "window/workers.h"

#include "compare/compare.h"
#include "compare/heatmap.h"
#include "scene/load.h"
#include "window/listing_diff.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace lightlab::window {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

GlResult renderGlJob(gl::SceneContext& context, const GlJob& job,
                     std::vector<std::string>& previous) {
  GlResult result;
  result.revision = job.revision;
  const auto start = Clock::now();
  result.refusals = scene::glRefusals(job.scene);
  if (!result.refusals.empty()) return result;
  const scene::PreparedScene prepared = scene::prepare(job.scene);
  result.prepareMs = msSince(start);
  result.frame = context.render(job.scene, prepared, job.request);
  result.totalMs = msSince(start);
  if (!result.frame.ok()) return result;
  // What the UI thread would otherwise spend time on: the picture it shows, the listing.
  result.display = image::quantize(result.frame.color);
  result.color = std::make_shared<const image::Image>(std::move(result.frame.color));
  result.frame.color = image::Image();
  result.listing = splitLines(result.frame.drawn.trace.listing());
  result.model = listingModel(result.frame.drawn.trace, job.scene);
  result.trace = std::make_shared<const gl::CallTrace>(std::move(result.frame.drawn.trace));
  result.frame.drawn.trace = gl::CallTrace();
  result.changed = previous.empty() ? std::vector<bool>(result.listing.size(), false)
                                    : changedLines(previous, result.listing);
  previous = result.listing;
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
  if (result.output->error.empty()) result.display = image::quantize(result.output->color);
  return result;
}

DiffResult diffJob(const DiffJob& job) {
  DiffResult d;
  d.revision = job.revision;
  d.scaleAsked = job.scale;
  if (!job.gl || !job.reference) return d;
  const image::Image& g = *job.gl;
  const reference::RenderOutput<float>& out = *job.reference;
  const image::Image& r = out.color;
  if (g.width != r.width || g.height != r.height || g.empty() ||
      out.object.size() != std::size_t(g.width) * std::size_t(g.height))
    return d;
  // Coverage from the reference on both sides: interior pixels are those more than a pixel
  // from a silhouette, where rasterization cannot decide the difference (compare/compare.h).
  compare::Coverage coverage;
  coverage.width = g.width;
  coverage.height = g.height;
  coverage.reference.resize(out.object.size());
  for (std::size_t i = 0; i < out.object.size(); ++i)
    coverage.reference[i] = out.object[i] != reference::kNoObject ? 1 : 0;
  coverage.gl = coverage.reference;
  const std::vector<compare::PixelClass> classes = compare::classify(coverage);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const float* a = g.at(x, y);
      const float* b = r.at(x, y);
      double e = 0;
      for (int c = 0; c < 3; ++c) e = std::max(e, double(std::fabs(a[c] - b[c])));
      d.maxAll = std::max(d.maxAll, e);
      if (classes[std::size_t(y) * std::size_t(g.width) + std::size_t(x)] ==
              compare::PixelClass::Interior &&
          e > d.maxInterior) {
        d.maxInterior = e;
        d.worstX = x;
        d.worstY = y;
      }
    }
  }
  d.scale = job.scale > 0 ? job.scale : std::max(d.maxInterior, 1e-9);
  d.heatmap = compare::heatmap(g, r, classes, d.scale);
  return d;
}

}  // namespace lightlab::window
