#include "compare/policy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace lightlab::compare {
namespace {

constexpr double kGlEpsilon = 1e-5;            // GL 2.1 §2.1.1: "about 1 part in 10^5"
constexpr double kFloatEpsilon = 0x1p-24;      // unit roundoff of binary32, round to nearest
constexpr double kInterpolationRoundings = 8;  // plane set-up 3, evaluation 4, 1/w 1 (tolerance.md)

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

EquationProfile profileOf(const scene::Scene& s) {
  EquationProfile p;
  const scene::LightingKey key = s.key();
  p.specular = key.specular;
  p.lights = key.lightCount;
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    if (!key.lights[i].enabled) continue;
    if (key.lights[i].spot) {
      p.spot = true;
      p.maxSpotExponent = std::max(p.maxSpotExponent, s.lights[i].spotExponent);
    }
    p.attenuation = p.attenuation || key.lights[i].attenuated;
  }
  if (p.specular)
    for (const auto& o : s.objects) {
      p.maxShininess = std::max(p.maxShininess, o.front.shininess);
      if (o.back && s.model.twoSide) p.maxShininess = std::max(p.maxShininess, o.back->shininess);
    }
  return p;
}

double glAllowance(const EquationProfile& p) {
  // Relative condition K of one colour channel (docs/tolerance.md): 10 for emission, ambient,
  // the normalized normal and n·L; 2 per light for its accumulation; the specular power
  // multiplies the ~7 roundings of n·ĥ by the shininess; the spot power the ~6 of −VP·ŝ by its
  // exponent; attenuation 4. The clamped colour is ≤ 1, so the absolute allowance is K·1e-5.
  double k = 10.0 + 2.0 * p.lights;
  if (p.specular) k += 7.0 * p.maxShininess + 1.0;
  if (p.spot) k += 6.0 * p.maxSpotExponent + 3.0;
  if (p.attenuation) k += 4.0;
  return k * kGlEpsilon;
}

namespace {
TolerancePart glPart(const EquationProfile& p) {
  const double k = glAllowance(p) / kGlEpsilon;
  return {"GL's accuracy through the equation", glAllowance(p),
          fmt("1e-5 (§2.1.1) × condition %.0f (shininess %.0f, spot exponent %.0f): "
              "docs/tolerance.md",
              k, p.maxShininess, p.maxSpotExponent)};
}
}  // namespace

Tolerance rasterFloatTolerance(const EquationProfile& p) {
  Tolerance t;
  t.unit = "float";
  t.parts.push_back(glPart(p));
  t.parts.push_back(
      {"float interpolation, both renderers", 2.0 * kInterpolationRoundings * kFloatEpsilon,
       "2 × 8 roundings of a colour ≤ 1 (set-up 3, plane evaluation 4, 1/w 1) × 2^-24"});
  return t;
}

Tolerance raster8Tolerance(const EquationProfile& p) {
  Tolerance t;
  t.unit = "8-bit levels";
  // The float images agree within the raster-float threshold δ (≪ 1/255), so their 8-bit
  // conversions round to the same level unless a rounding boundary lies within δ: then they
  // differ by exactly one level.
  const double delta = rasterFloatTolerance(p).threshold();
  t.parts.push_back({"a rounding boundary within the float threshold", 1.0,
                     fmt("round-half-even of values within δ = %.3g (< 1/255) of each other "
                         "differ by at most 1 level",
                         delta)});
  return t;
}

Tolerance vertexTolerance(const EquationProfile& p) {
  Tolerance t;
  t.unit = "float";
  t.parts.push_back(glPart(p));
  return t;
}

Tolerance probeTolerance(const EquationProfile& p) {
  Tolerance t;
  t.unit = "float";
  t.parts.push_back(glPart(p));
  return t;
}

}  // namespace lightlab::compare
