// The predicted error bounds of reference/bound.h against the truth in __float128
// (reference/quad.h).
//
// 1. Over seeded random trials (std::mt19937, fixed seed: random lights of every kind,
//    materials, points, normals, local and infinite viewer, two-sided, separate specular), the
//    reference's float result never exceeds its predicted bound Bound<Quad, FloatArithmetic>
//    (docs/error-bounds.md: every operation's rounding u|z| plus the propagation of its inputs'
//    errors; pow multiplies the relative error of its base by the exponent), per channel, and
//    its double result never exceeds Bound<Quad, DoubleArithmetic>. The bound is not vacuous: the
//    median of error/bound is reported and asserted above a floor.
// 2. One set of rules (reference/bound.h) on two truths: against __float128 (FloatArithmetic)
//    and against long double (Bound<long double, FloatRounding>, the reference's per-pixel bound)
//    the float bounds agree to 10⁻⁶ relative where both apply (they differ only by the truth's own
//    unit, 2^-112 against 2^-64).
// 3. GL's allowance is the same condition numbers carried with 10⁻⁵ in place of u = 2^-24: the
//    ratio of the two bounds is 10⁻⁵/2^-24 ≈ 167.77 wherever first-order terms dominate.
// 4. Directed cases: the specular power's condition number is the shininess, 0⁰ = 1 is exact,
//    f_i and the spot cone flag their jumps, overflow and flushed underflow are unbounded, and
//    the Mesa shininess-0 bug (docs/lighting.md) is outside GL's allowance.
#include "reference/bound.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/quad.h"

#include "random_setup.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace lightlab::reference {
namespace {

using test_support::Random;
using test_support::randomLight;
using test_support::randomMaterial;
using test_support::randomSetup;

using LD = long double;
using QF = Bound<Quad, FloatArithmetic>;
using QD = Bound<Quad, DoubleArithmetic>;
using QG = Bound<Quad, GlSpecification>;
using LF = Bound<LD, FloatRounding>;  // float against the long double truth

constexpr std::uint32_t kSeed = 20240613u;
constexpr int kSetups = 3000;
constexpr int kPointsPerSetup = 4;

template <class T>
glm::vec<4, T> widen4(const glm::vec4& v) {
  return glm::vec<4, T>(T(v.x), T(v.y), T(v.z), T(v.w));
}
template <class T>
glm::vec<3, T> widen3(const glm::vec3& v) {
  return glm::vec<3, T>(T(v.x), T(v.y), T(v.z));
}
// The eight channels of a lit colour: primary rgba, secondary rgba.
template <class T>
std::array<T, 8> channels(const LitColor<T>& c) {
  return {c.primary[0],   c.primary[1],   c.primary[2],   c.primary[3],
          c.secondary[0], c.secondary[1], c.secondary[2], c.secondary[3]};
}

LD median(std::vector<LD> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct Trials {
  std::size_t values = 0, nonzero = 0, unstable = 0;
  std::size_t violations = 0;  // channels whose error exceeds its bound
  std::string firstViolation;
  LD maxFloatRatio = 0, maxDoubleRatio = 0, maxFloatError = 0;
  std::vector<LD> floatRatios, doubleRatios, glOverFloat, quadOverLongDouble;
};

Trials runTrials() {
  Trials t;
  Random r(kSeed);
  for (int s = 0; s < kSetups; ++s) {
    const LightingSetup<float> f = randomSetup(r);
    const LightingSetup<double> d = widenSetup<double>(f);
    const LightingSetup<Quad> q = widenSetup<Quad>(f);
    const LightingSetup<long double> ld = widenSetup<long double>(f);
    const Lighting<float> single(f);
    const Lighting<double> twice(d);
    const Lighting<Quad> truth(q);
    const Lighting<QF> floatBound(boundSetup<FloatArithmetic>(q, f));
    const Lighting<QD> doubleBound(boundSetup<DoubleArithmetic>(q, d));
    const Lighting<QG> glBound(boundSetup<GlSpecification>(q, q));
    const Lighting<LF> longDoubleBound(boundSetup<FloatRounding>(ld, f));
    for (int k = 0; k < kPointsPerSetup; ++k) {
      glm::vec4 p(r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-15, -1), 1.0f);
      if (r.chance(0.1)) p *= r.uniform(0.5f, 2.0f);  // the same point, w != 1
      glm::vec3 n = r.unit();
      if (r.chance(0.1)) n *= r.uniform(0.5f, 1.5f);  // not unit: GL_NORMALIZE off
      const bool back = r.chance(0.5);
      const auto cf = channels(single.shade(p, n, back));
      const auto cd = channels(twice.shade(widen4<double>(p), widen3<double>(n), back));
      const auto ct = channels(truth.shade(widen4<Quad>(p), widen3<Quad>(n), back));
      const auto bf = channels(floatBound.shade(widen4<QF>(p), widen3<QF>(n), back));
      const auto bd = channels(doubleBound.shade(widen4<QD>(p), widen3<QD>(n), back));
      const auto bg = channels(glBound.shade(widen4<QG>(p), widen3<QG>(n), back));
      const auto bb = channels(longDoubleBound.shade(widen4<LF>(p), widen3<LF>(n), back));
      for (int c = 0; c < 8; ++c) {
        ++t.values;
        // The bound's value is the truth, bit for bit (the same operations in __float128).
        EXPECT_TRUE(bf[c].value == ct[c]) << "setup " << s << " point " << k << " channel " << c;
        const LD truthValue = static_cast<LD>(ct[c]);
        const LD ef = std::fabs(static_cast<LD>(cf[c]) - truthValue);
        const LD ed = static_cast<LD>(quadAbs(Quad(cd[c]) - ct[c]));
        if (!(ef <= bf[c].error) || !(ed <= bd[c].error)) {
          if (t.violations++ == 0) {
            std::ostringstream m;
            m << "setup " << s << " point " << k << " channel " << c << ": float |" << cf[c]
              << " - " << double(truthValue) << "| = " << double(ef) << " (bound "
              << double(bf[c].error) << "), double error " << double(ed) << " (bound "
              << double(bd[c].error) << ")";
            t.firstViolation = m.str();
          }
        }
        t.unstable += bf[c].unstable ? 1 : 0;
        t.maxFloatError = std::max(t.maxFloatError, ef);
        if (bf[c].error > 0) {
          ++t.nonzero;
          t.floatRatios.push_back(ef / bf[c].error);
          t.maxFloatRatio = std::max(t.maxFloatRatio, ef / bf[c].error);
          if (bd[c].error > 0) {
            t.doubleRatios.push_back(ed / bd[c].error);
            t.maxDoubleRatio = std::max(t.maxDoubleRatio, ed / bd[c].error);
          }
          if (!bf[c].unstable && !bg[c].unstable)
            t.glOverFloat.push_back(bg[c].error / bf[c].error);
          if (bb[c].error > 0 && !bb[c].unstable)
            t.quadOverLongDouble.push_back(bf[c].error / bb[c].error);
        }
        // GL's allowance is never tighter than float's rounding (10⁻⁵ > 2^-24 in every rule).
        EXPECT_GE(bg[c].error, bf[c].error * (1 - 1e-9L)) << "setup " << s << " channel " << c;
      }
    }
  }
  return t;
}

const Trials& trials() {
  static const Trials t = runTrials();
  return t;
}

TEST(ReferenceBound, FloatAndDoubleErrorsNeverExceedTheirBoundsAgainstQuad) {
  const Trials& t = trials();
  const LD floatMedian = median(t.floatRatios), doubleMedian = median(t.doubleRatios);
  std::cout << "[ reference_bound ] " << t.values << " channels (" << kSetups << " setups x "
            << kPointsPerSetup << " points x 8), " << t.nonzero << " with a non-zero bound, "
            << t.unstable << " unstable\n"
            << "[ reference_bound ] float:  max |float - quad| = " << double(t.maxFloatError)
            << ", error/bound median " << double(floatMedian) << ", max " << double(t.maxFloatRatio)
            << "\n"
            << "[ reference_bound ] double: error/bound median " << double(doubleMedian) << ", max "
            << double(t.maxDoubleRatio) << "\n";
  EXPECT_EQ(t.values, std::size_t(kSetups) * kPointsPerSetup * 8);
  EXPECT_EQ(t.violations, 0u) << t.firstViolation;
  EXPECT_LE(t.maxFloatRatio, 1.0L);
  EXPECT_LE(t.maxDoubleRatio, 1.0L);
  // Not vacuous. The bound adds worst cases (every rounding at u, with aligned signs), so the
  // typical actual error is a fraction of it: lighting.h's analysis measured a median of 0.054
  // against long double. A floor of 0.01 fails a bound inflated tenfold.
  EXPECT_GT(floatMedian, 0.01L);
  EXPECT_GT(t.maxFloatRatio, 0.5L);  // somewhere the bound is nearly reached
}

TEST(ReferenceBound, FloatBoundIsTheSameOnBothTruths) {
  const Trials& t = trials();
  ASSERT_FALSE(t.quadOverLongDouble.empty());
  const auto [lo, hi] =
      std::minmax_element(t.quadOverLongDouble.begin(), t.quadOverLongDouble.end());
  std::cout << "[ reference_bound ] float bound, __float128 / long double truth: [" << double(*lo)
            << ", " << double(*hi) << "]\n";
  // Same rules; the two differ by the truth's unit (2^-112 against 2^-64: relative 2^-40) and by
  // evaluating the value in __float128 rather than long double (relative 10⁻¹⁹ in each term).
  EXPECT_NEAR(double(*lo), 1.0, 1e-6);
  EXPECT_NEAR(double(*hi), 1.0, 1e-6);
}

TEST(ReferenceBound, GlAllowanceIsTheSameConditionNumbersWithOnePartIn1e5) {
  const Trials& t = trials();
  ASSERT_FALSE(t.glOverFloat.empty());
  const LD m = median(t.glOverFloat);
  const LD expected = GlSpecification::unit / FloatArithmetic::unit;  // 167.77
  std::cout << "[ reference_bound ] GL allowance / float bound: median " << double(m)
            << " (10^-5 / 2^-24 = " << double(expected) << ")\n";
  // First order the bounds are κ·u: the ratio is the ratio of the units. Second-order terms
  // (u²κ, the pow corners) raise it a little for GL; pow's own error is 1e-5 against 2^-23 (half
  // the ratio) and lowers it where pow's rounding dominates.
  EXPECT_GT(double(m), 0.5 * double(expected));
  EXPECT_LT(double(m), 1.05 * double(expected));
}

// --- directed cases --------------------------------------------------------------------------

// One directional light at L, infinite viewer; white specular only.
LightingSetup<float> specularSetup(const glm::vec3& l, float shininess) {
  LightingSetup<float> s;
  LightEye<float> light;
  light.position = glm::vec4(l, 0.0f);
  light.specular = glm::vec4(1.0f);
  light.diffuse = glm::vec4(0, 0, 0, 1);
  s.lights.push_back(light);
  s.front.ambient = s.front.diffuse = s.front.emission = glm::vec4(0, 0, 0, 1);
  s.front.specular = glm::vec4(1.0f);
  s.front.shininess = shininess;
  s.back = s.front;
  s.sceneAmbient = glm::vec4(0, 0, 0, 1);
  refreshKey(s);
  return s;
}

template <class M>
LitColor<Bound<Quad, M>> boundAt(const LightingSetup<float>& f, const glm::vec3& p,
                                 const glm::vec3& n, bool normalize = false) {
  const LightingSetup<Quad> q = widenSetup<Quad>(f);
  using B = Bound<Quad, M>;
  const Lighting<B> l(boundSetup<M>(q, f));
  return l.shade(glm::vec<4, B>(B(p.x), B(p.y), B(p.z), B(1)), glNormal(widen3<B>(n), normalize),
                 false);
}

TEST(ReferenceBound, SpecularPowerMultipliesTheRelativeErrorByTheShininess) {
  // n at 1 − n·h = 2^-10 from the half vector (0, 0, 1) of L = (0, 0, 1).
  const double theta = std::acos(1.0 - std::ldexp(1.0, -10));
  const glm::vec3 n(float(std::sin(theta)), 0.0f, float(std::cos(theta)));
  LD relative[3];
  const float shininess[3] = {1.0f, 16.0f, 128.0f};
  for (int i = 0; i < 3; ++i) {
    const auto b = boundAt<GlSpecification>(specularSetup({0, 0, 1}, shininess[i]), {0, 0, -3}, n);
    relative[i] = b.primary[0].error / static_cast<LD>(b.primary[0].value);
  }
  std::cout << "[ reference_bound ] GL relative allowance of (n·h)^s at s = 1, 16, 128: "
            << double(relative[0]) << ", " << double(relative[1]) << ", " << double(relative[2])
            << "\n";
  // Relative error s·e(n·h)/(n·h) + the products: growth from 16 to 128 is close to 8.
  EXPECT_GT(double(relative[2] / relative[1]), 6.0);
  EXPECT_LT(double(relative[2] / relative[1]), 8.5);
  EXPECT_GT(relative[1], relative[0]);
}

TEST(ReferenceBound, ZeroToTheZeroIsExactlyOne) {
  // Shininess 0, n·h < 0 but n·L > 0: (n⊙h)^0 = 0⁰ = 1 (§2.1.1): the specular term is the whole
  // product, exactly, with no allowance beyond its own products.
  const auto b = boundAt<GlSpecification>(specularSetup({1, 0, 0}, 0.0f), {0, 0, -3},
                                          glm::vec3(0.6f, 0.0f, -0.8f));
  EXPECT_TRUE(b.primary[0].value == Quad(1));
  EXPECT_EQ(b.primary[0].error, 0.0L);  // 1·1 products and an exact 1: exact (§2.1.1)
  EXPECT_FALSE(b.primary[0].unstable);
}

TEST(ReferenceBound, TheMesaShininessZeroBugIsOutsideTheAllowance) {
  // docs/lighting.md: light 0 at (0,0,1,1), specular 1, k0 = 2; material specular 1, shininess
  // 0; a point at the origin, normal (0.6, 0, 0.8). The specification gives 0.5; llvmpipe gives
  // 0.4182558 = 0.5·0.8^0.8 (measured).
  LightingSetup<float> s = specularSetup({0, 0, 1}, 0.0f);
  s.lights[0].position = glm::vec4(0, 0, 1, 1);
  s.lights[0].attenuation = glm::vec3(2, 0, 0);
  refreshKey(s);
  const auto b = boundAt<GlSpecification>(s, {0, 0, 0}, glm::vec3(0.6f, 0.0f, 0.8f));
  const LD truth = static_cast<LD>(b.primary[0].value);
  EXPECT_NEAR(double(truth), 0.5, 1e-15);
  EXPECT_LT(b.primary[0].error, 1e-4L);
  EXPECT_GT(std::fabs(0.4182558L - truth), 100 * b.primary[0].error);
}

TEST(ReferenceBound, TheDiffuseSwitchFlagsItsJump) {
  // n·L = 2^-30 along a generic direction: its error exceeds it, the specular term may be on or
  // off, the bound covers the whole term and says so.
  const glm::vec3 l = glm::normalize(glm::vec3(1.0f, 0.3f, 0.2f));
  const glm::vec3 t = glm::normalize(glm::cross(l, glm::vec3(0, 0, 1)));
  const float c = std::ldexp(1.0f, -30);
  const glm::vec3 n = glm::normalize(c * l + t);
  const auto b = boundAt<GlSpecification>(specularSetup(l, 0.0f), {0, 0, -3}, n);
  EXPECT_TRUE(b.primary[0].unstable);
  EXPECT_GE(b.primary[0].error, 0.999L);  // the whole specular product, 1
}

TEST(ReferenceBound, OverflowAndFlushedUnderflowAreUnbounded) {
  // (n·h)^128 with |n| = 2^32: the power overflows float (and GL's single precision).
  const glm::vec3 n(0.0f, 0.0f, std::ldexp(1.0f, 32));
  const auto over = boundAt<FloatArithmetic>(specularSetup({0, 0, 1}, 128.0f), {0, 0, -3}, n);
  EXPECT_TRUE(over.primary[0].unbounded);
  // GL_NORMALIZE of |n| = 2^-70: |n|² = 2^-140 is a float subnormal (fine for float, which keeps
  // subnormals) but below GL's required range, which may flush it: the allowance is unbounded.
  const glm::vec3 tiny(0.0f, std::ldexp(0.6f, -70), std::ldexp(0.8f, -70));
  const auto glTiny =
      boundAt<GlSpecification>(specularSetup({0, 0.6f, 0.8f}, 10.0f), {0, 0, -3}, tiny, true);
  const auto floatTiny =
      boundAt<FloatArithmetic>(specularSetup({0, 0.6f, 0.8f}, 10.0f), {0, 0, -3}, tiny, true);
  EXPECT_TRUE(glTiny.primary[0].unbounded);
  EXPECT_FALSE(floatTiny.primary[0].unbounded);
  // Finite, but not small: the products (0.6·2^-70)² are subnormal, each carrying up to 2^-149
  // absolute (2^-9 relative to |n|² = 2^-140), and the shininess 10 multiplies the normal's
  // relative error: about 10⁻², where a normal-range normal gives 10⁻⁶.
  EXPECT_TRUE(std::isfinite(double(floatTiny.primary[0].error)));
  EXPECT_LT(floatTiny.primary[0].error, 0.1L);
}

TEST(ReferenceBound, QuadTruthIsTheLongDoubleResultToItsPrecision) {
  Random r(kSeed + 1);
  for (int s = 0; s < 200; ++s) {
    const LightingSetup<float> f = randomSetup(r);
    const Lighting<Quad> q(widenSetup<Quad>(f));
    const Lighting<long double> l(widenSetup<long double>(f));
    const glm::vec4 p(r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-15, -1), 1.0f);
    const glm::vec3 n = r.unit();
    const auto a = channels(q.shade(widen4<Quad>(p), widen3<Quad>(n), false));
    const auto b = channels(l.shade(widen4<long double>(p), widen3<long double>(n), false));
    for (int c = 0; c < 8; ++c) {
      // long double's own error: κ·2^-64 with κ up to ~10^4 here (the float bounds say so).
      EXPECT_NEAR(double(static_cast<LD>(a[c]) - b[c]), 0.0, 1e-14) << "setup " << s;
    }
  }
}

}  // namespace
}  // namespace lightlab::reference
