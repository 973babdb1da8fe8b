// The lighting equation over seeded random trials (std::mt19937, fixed seed): thousands of
// random lights, materials, normals and positions.
//
// 1. Specialized == generic, bit for bit, in float (and double, long double).
// 2. float against long double, asserted per sample with a DERIVED bound: the running error
//    analysis Bound<long double, FloatRounding> (reference/bound.h) replays the float evaluation
//    and carries, through every operation, a bound on how far the float result can be:
//      + −   |ẑ − z| ≤ u|z| + (1 + u)(e_x + e_y)
//      ×     |ẑ − z| ≤ u|z| + (1 + u)(|x|e_y + |y|e_x + e_x e_y) + η
//      ÷     |ẑ − z| ≤ u|z| + (1 + u)(e_x + |z|e_y)/(|y| − e_y) + η
//      √     |ẑ − z| ≤ u|z| + (1 + u)·min(√e_x, e_x/(√x + √(x − e_x)))
//      pow   the extremes of x^y over [x ± e_x] (monotone), plus pow's own 1 ulp: so the
//            relative error of n·ĥ is multiplied by s, the condition number of x^s
//      max, clamp   non-expansive: the image of [x ± e]
//      f_i, spot cone   a jump of the whole term where the float may land on the other side
//    with u = 2^-24 (+ 2^-64 for the long double truth itself), η = 2^-149 (underflow);
//    docs/lighting.md derives each rule. The assertion is |float − long double| ≤ bound per
//    channel per sample; the maximum of error/bound is reported (and must be ≤ 1).
// 3. The bound's value is the long double result (it runs the same operations).
#include "reference/bound.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"

#include "random_setup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <random>
#include <sstream>

namespace lightlab::reference {
namespace {

using test_support::Random;
using test_support::randomLight;
using test_support::randomMaterial;
using test_support::randomSetup;

using LD = long double;
using B = Bound<LD, FloatRounding>;

constexpr std::uint32_t kSeed = 20240613u;
constexpr int kSetups = 5000;
constexpr int kPointsPerSetup = 4;

struct Point {
  glm::vec4 position;
  glm::vec3 normal;
  bool backFace;
};

Point randomPoint(Random& r) {
  Point p;
  p.position = glm::vec4(r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-15, -1), 1.0f);
  if (r.chance(0.1)) p.position *= r.uniform(0.5f, 2.0f);  // the same point, w != 1
  p.normal = r.unit();
  if (r.chance(0.1)) p.normal *= r.uniform(0.5f, 1.5f);  // not unit: GL_NORMALIZE off
  p.backFace = r.chance(0.5);
  return p;
}

template <class T>
bool sameBits(const LitColor<T>& a, const LitColor<T>& b) {
  // Compare the value bits only (long double has 6 padding bytes per element).
  for (int c = 0; c < 4; ++c) {
    const T x[2] = {a.primary[c], a.secondary[c]};
    const T y[2] = {b.primary[c], b.secondary[c]};
    for (int k = 0; k < 2; ++k) {
      unsigned char bx[sizeof(T)] = {}, by[sizeof(T)] = {};
      std::memcpy(bx, &x[k], sizeof(T) > 10 ? 10 : sizeof(T));
      std::memcpy(by, &y[k], sizeof(T) > 10 ? 10 : sizeof(T));
      if (std::memcmp(bx, by, sizeof(T)) != 0) return false;
    }
  }
  return true;
}

template <class T>
void expectSpecializedIsGeneric() {
  Random r(kSeed);
  int samples = 0;
  for (int s = 0; s < kSetups; ++s) {
    const LightingSetup<T> setup = widenSetup<T>(randomSetup(r));
    const Lighting<T> lighting(setup);
    for (int k = 0; k < kPointsPerSetup; ++k) {
      const Point p = randomPoint(r);
      const glm::vec<4, T> pos(T(p.position.x), T(p.position.y), T(p.position.z), T(p.position.w));
      const glm::vec<3, T> n(T(p.normal.x), T(p.normal.y), T(p.normal.z));
      const LitColor<T> a = lighting.shade(pos, n, p.backFace);
      const LitColor<T> b = lighting.shadeGeneric(pos, n, p.backFace);
      ASSERT_TRUE(sameBits(a, b)) << "setup " << s << " point " << k;
      ++samples;
    }
  }
  EXPECT_EQ(samples, kSetups * kPointsPerSetup);
}

TEST(ReferenceRandom, SpecializedIsGenericBitForBitInFloat) { expectSpecializedIsGeneric<float>(); }
TEST(ReferenceRandom, SpecializedIsGenericInDouble) { expectSpecializedIsGeneric<double>(); }
TEST(ReferenceRandom, SpecializedIsGenericInLongDouble) {
  expectSpecializedIsGeneric<long double>();
}

TEST(ReferenceRandom, FloatAgainstLongDoubleWithinTheDerivedBound) {
  Random r(kSeed);
  int samples = 0, unstable = 0, lights = 0;
  LD maxRatio = 0, maxRatioStable = 0, maxError = 0, sumBound = 0;
  int channels = 0;
  for (int s = 0; s < kSetups; ++s) {
    const LightingSetup<float> f = randomSetup(r);
    const LightingSetup<LD> t = widenSetup<LD>(f);
    const LightingSetup<B> b = boundSetup<FloatRounding>(t, f);
    const Lighting<float> lf(f);
    const Lighting<LD> lt(t);
    lights += static_cast<int>(f.lights.size());
    for (int k = 0; k < kPointsPerSetup; ++k) {
      const Point p = randomPoint(r);
      const LitColor<float> cf = lf.shade(p.position, p.normal, p.backFace);
      const LitColor<LD> ct =
          lt.shade(glm::vec<4, LD>(p.position), glm::vec<3, LD>(p.normal), p.backFace);
      const LitColor<B> cb = errorBound<FloatRounding>(b, p.position, p.normal, p.backFace);
      bool sampleUnstable = false;
      for (int c = 0; c < 8; ++c) {
        const float vf = c < 4 ? cf.primary[c] : cf.secondary[c - 4];
        const LD vt = c < 4 ? ct.primary[c] : ct.secondary[c - 4];
        const B vb = c < 4 ? cb.primary[c] : cb.secondary[c - 4];
        // The bound runs the long double operations themselves.
        ASSERT_EQ(vb.value, vt) << "setup " << s << " point " << k << " channel " << c;
        const LD error = std::fabs(static_cast<LD>(vf) - vt);
        ASSERT_LE(error, vb.error)
            << "setup " << s << " point " << k << " channel " << c << ": float " << vf
            << ", long double " << static_cast<double>(vt) << ", bound "
            << static_cast<double>(vb.error);
        sampleUnstable = sampleUnstable || vb.unstable;
        maxError = std::max(maxError, error);
        if (vb.error > 0) {
          const LD ratio = error / vb.error;
          maxRatio = std::max(maxRatio, ratio);
          if (!vb.unstable) {
            maxRatioStable = std::max(maxRatioStable, ratio);
            sumBound += vb.error;
            ++channels;
          }
        }
      }
      unstable += sampleUnstable ? 1 : 0;
      ++samples;
    }
  }
  std::ostringstream summary;
  summary << "seed " << kSeed << ": " << samples << " samples, " << lights << " lights over "
          << kSetups << " setups; max |float - long double| " << static_cast<double>(maxError)
          << "; max error/bound " << static_cast<double>(maxRatio) << " (stable samples "
          << static_cast<double>(maxRatioStable) << "); mean stable bound "
          << static_cast<double>(sumBound / std::max(channels, 1)) << "; unstable samples "
          << unstable;
  std::cout << summary.str() << "\n";
  RecordProperty("summary", summary.str());
  EXPECT_LE(maxRatio, 1.0L);
  // The bound is not vacuous: somewhere the float error comes within a factor 20 of it.
  // Measured with this seed: max ratio 0.976, median 0.054, 99.9th percentile 0.75.
  EXPECT_GE(maxRatioStable, 0.05L);
  // Discontinuities straddled by the bound are rare under this distribution.
  EXPECT_LT(unstable, samples / 20);
}

// The bound across a discontinuity: float and long double may fall on different sides, and
// the bound must then cover the whole jump (and say so).
void expectBoundHolds(const LightingSetup<float>& f, const glm::vec4& p, const glm::vec3& n,
                      bool expectUnstable) {
  const LightingSetup<LD> t = widenSetup<LD>(f);
  const LitColor<float> cf = shade(f, p, n, false);
  const LitColor<LD> ct = shade(t, glm::vec<4, LD>(p), glm::vec<3, LD>(n), false);
  const LitColor<B> cb = errorBound<FloatRounding>(boundSetup<FloatRounding>(t, f), p, n, false);
  bool unstable = false;
  for (int c = 0; c < 4; ++c) {
    EXPECT_LE(std::fabs(static_cast<LD>(cf.primary[c]) - ct.primary[c]), cb.primary[c].error);
    EXPECT_LE(std::fabs(static_cast<LD>(cf.secondary[c]) - ct.secondary[c]), cb.secondary[c].error);
    unstable = unstable || cb.primary[c].unstable || cb.secondary[c].unstable;
  }
  EXPECT_EQ(unstable, expectUnstable);
  if (expectUnstable) {
    EXPECT_GE(cb.secondary.x.error, 0.25L);  // the whole specular term
  }
}

TEST(ReferenceBound, CoversTheSpecularSwitchAtGrazingLight) {
  // n·VP within rounding of 0 (n ⟂ VP up to float rounding): f_i may flip, and with it the
  // whole specular term s_cm·s_cli·(n ⊙ ĥ)^s.
  LightingSetup<float> s;
  s.key.separateSpecular = true;
  LightEye<float> l;
  l.position = glm::vec4(0.8f, -0.6f, 0.0f, 0.0f);
  l.specular = glm::vec4(1.0f);
  s.lights = {l};
  s.front.specular = glm::vec4(1.0f);
  s.front.shininess = 0.0f;  // (n ⊙ ĥ)^0 = 1: the jump is the full product
  s.back = s.front;
  refreshKey(s);
  expectBoundHolds(s, glm::vec4(0, 0, -5, 1), glm::vec3(0.6f, 0.8f, 0.0f), true);
  // Well away from grazing, the same light is stable.
  expectBoundHolds(s, glm::vec4(0, 0, -5, 1), glm::vec3(0.8f, -0.5f, 0.3f), false);
}

TEST(ReferenceBound, CoversTheSpotConeEdge) {
  // Vertex exactly 30° off the spot axis: the float cos(30°) (Mesa's cosf) and the exact one
  // differ by ~1e-8, as much as the computed spot dot may: the cone test is undecided.
  LightingSetup<float> s;
  s.key.separateSpecular = true;
  LightEye<float> l;
  l.position = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  l.specular = glm::vec4(1.0f);
  l.diffuse = glm::vec4(1.0f);
  l.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  l.spotCutoff = 30.0f;
  l.spotCosCutoff = spotCosCutoff<float>(30.0f);
  s.lights = {l};
  s.front.specular = glm::vec4(1.0f);
  s.back = s.front;
  refreshKey(s);
  const float angle = 30.0f * 3.14159265358979f / 180.0f;
  const glm::vec4 p(std::sin(angle), 0.0f, -std::cos(angle), 1.0f);
  expectBoundHolds(s, p, glm::vec3(0.0f, 0.0f, 1.0f), true);
}

}  // namespace
}  // namespace lightlab::reference
