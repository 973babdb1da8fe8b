#include "compare/compare.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace lightlab::compare {

const char* name(PixelClass c) {
  switch (c) {
    case PixelClass::Background:
      return "background";
    case PixelClass::Interior:
      return "interior";
    case PixelClass::Edge:
      return "edge";
    case PixelClass::Unstable:
      return "unstable";
    case PixelClass::CoverageMismatch:
      return "coverage mismatch";
  }
  return "?";
}

std::vector<PixelClass> classify(const Coverage& c) {
  const int w = c.width, h = c.height;
  std::vector<PixelClass> out(std::size_t(w) * std::size_t(h), PixelClass::Background);
  auto idx = [w](int x, int y) { return std::size_t(y) * std::size_t(w) + std::size_t(x); };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = idx(x, y);
      const bool g = c.gl[i] != 0, r = c.reference[i] != 0;
      if (g != r) {
        out[i] = PixelClass::CoverageMismatch;
        continue;
      }
      if (!g) continue;
      // Edge: some 8-neighbour is not covered by both (a silhouette within a pixel).
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;  // the image border is no edge
          const std::size_t j = idx(xx, yy);
          edge = !(c.gl[j] && c.reference[j]);
        }
      if (edge)
        out[i] = PixelClass::Edge;
      else if (!c.unstable.empty() && c.unstable[i])
        out[i] = PixelClass::Unstable;
      else
        out[i] = PixelClass::Interior;
    }
  }
  return out;
}

double Tolerance::threshold() const {
  double t = 0;
  for (const auto& p : parts) t += p.value;
  return t;
}

std::uint32_t ulpDistance(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<std::uint32_t>::max();
  // Map the float's bits onto a monotonic integer line (negative floats reversed).
  auto ordered = [](float f) {
    const std::int64_t i = std::bit_cast<std::int32_t>(f);
    return i < 0 ? std::int64_t(std::numeric_limits<std::int32_t>::min()) - i : i;
  };
  const std::int64_t d = ordered(a) - ordered(b);
  const std::int64_t m = d < 0 ? -d : d;
  return m > std::numeric_limits<std::uint32_t>::max() ? std::numeric_limits<std::uint32_t>::max()
                                                       : std::uint32_t(m);
}

namespace {

int ulpBucket(std::uint32_t ulps) {
  if (ulps == 0) return 0;
  const int b = 1 + std::bit_width(ulps) - 1;  // 1: 1 ulp, 2: 2-3, 3: 4-7, …
  return std::min(b, 21);
}

struct Accumulator {
  Metrics m;
  double sumAbs = 0, sumSq = 0;
  std::size_t values = 0;
  void finish(double peak) {
    if (values) {
      m.meanAbs = sumAbs / double(values);
      m.rms = std::sqrt(sumSq / double(values));
      m.psnr =
          m.rms > 0 ? 20.0 * std::log10(peak / m.rms) : std::numeric_limits<double>::infinity();
    }
  }
};

}  // namespace

Comparison compareImages(const image::Image& gl, const image::Image& reference,
                         const std::vector<PixelClass>& classes, const Tolerance& tolerance,
                         double scale) {
  Comparison c;
  c.width = gl.width;
  c.height = gl.height;
  c.tolerance = tolerance;
  const double threshold = tolerance.threshold();
  Accumulator interior, edge, unstable;
  for (int y = 0; y < gl.height; ++y) {
    for (int x = 0; x < gl.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(gl.width) + std::size_t(x);
      const PixelClass cls = classes[i];
      ++c.classCounts[std::size_t(cls)];
      Accumulator* acc = cls == PixelClass::Interior   ? &interior
                         : cls == PixelClass::Edge     ? &edge
                         : cls == PixelClass::Unstable ? &unstable
                                                       : nullptr;
      if (!acc) continue;
      ++acc->m.pixels;
      const float* g = gl.at(x, y);
      const float* r = reference.at(x, y);
      double pixelMax = 0;
      std::uint32_t pixelUlps = 0;
      for (int ch = 0; ch < 3; ++ch) {
        // 8-bit images hold level/255 as float: round back to the level they came from.
        const double gv = scale == 1.0 ? double(g[ch]) : std::nearbyint(double(g[ch]) * scale);
        const double rv = scale == 1.0 ? double(r[ch]) : std::nearbyint(double(r[ch]) * scale);
        const double d = std::fabs(gv - rv);
        pixelMax = std::max(pixelMax, d);
        acc->sumAbs += d;
        acc->sumSq += d * d;
        ++acc->values;
        if (d > threshold) ++acc->m.valuesOverThreshold;
        if (scale == 1.0) {
          const std::uint32_t ulps = ulpDistance(g[ch], r[ch]);
          ++acc->m.ulpHistogram[std::size_t(ulpBucket(ulps))];
          pixelUlps = std::max(pixelUlps, ulps);
        }
        if (d > acc->m.maxAbs || acc->m.worstX < 0) {
          acc->m.maxAbs = d;
          acc->m.worstX = x;
          acc->m.worstY = y;
          acc->m.worstChannel = ch;
          acc->m.worstGl = gv;
          acc->m.worstReference = rv;
        }
      }
      if (pixelMax == 0) ++acc->m.exactPixels;
      // One unit: 1 level for 8-bit images, 1 ulp per channel for float images.
      if (scale == 1.0 ? pixelUlps <= 1 : pixelMax <= 1.0) ++acc->m.within1Pixels;
    }
  }
  const double peak = scale;  // 1 for float, 255 for 8-bit levels
  interior.finish(peak);
  edge.finish(peak);
  unstable.finish(peak);
  c.interior = interior.m;
  c.edge = edge.m;
  c.unstable = unstable.m;
  const std::size_t allowed =
      std::size_t(std::floor(tolerance.failFraction * double(interior.values)));
  c.pass = c.interior.valuesOverThreshold <= allowed;
  c.verdict = c.pass ? "PASS"
                     : "FAIL: " + std::to_string(c.interior.valuesOverThreshold) +
                           " interior values over the threshold";
  return c;
}

}  // namespace lightlab::compare
