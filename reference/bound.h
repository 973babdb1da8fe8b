// The reference's one error-bound system: a running error analysis of the lighting equation
// (lighting.h) in the spirit of pbrt's gamma(n). Bound<Exact, Model> is a number type: the
// equation compiles on it (Lighting<Bound<E, M>>), and every operation carries
//   value      the expression evaluated in Exact (long double, or __float128 in quad.h),
//   error      a bound on how far an arithmetic Model evaluating the same code on the same
//              inputs can be from value (+inf when the model bounds nothing),
//   unstable   a discontinuity (f_i at n·VP = 0, the spot cone, and for models that flag kinks
//              a saturating clamp) lies within the error,
//   unbounded  some operation upstream left the model's range (overflow, a divisor or square
//              root that may reach 0, NaN); only models that track their range set it.
// The rules are written once, here; the models below are their parameters. docs/lighting.md
// ("Error bound") and docs/error-bounds.md derive each rule.
#pragma once

#include "reference/lighting.h"
#include "reference/lighting_setup.h"

#include <glm/glm.hpp>

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

namespace lightlab::reference {

// ---------------------------------------------------------------------------------------------
// Arithmetic models. unit: the relative error of one + − × ÷ √ (u); powRelative: pow's own
// relative error; underflow: the absolute error a product, quotient or pow may add (gradual
// underflow: the subnormal spacing; flush to zero: the smallest normal); sumUnderflow: the same
// for a sum (0 with gradual underflow, where a tiny sum is exact); flushInputs: inputs below the
// smallest normal may be read as 0; overflow: beyond it a result may be ±inf. tracksRange: the
// model marks results `unbounded` (and its bound +inf) where its range may be left; flagsKinks:
// max(·, 0) and the clamp flag `unstable` where they may saturate within the error. Each unit
// includes the truth's own rounding (the bound is on |model − truth|, not on |model − exact|).

// float judged against a long double truth (u = 2^-24, plus the truth's own 2^-64). The
// analysis of the reference's float path against its long double result: it assumes float's
// range is never left (no overflow, no `unbounded`: an exact 0 factor absorbs even an infinite
// error, a NaN error stays NaN) and flags only the jumps, not the kinks.
struct FloatRounding {
  static constexpr const char* kName = "float (long double truth)";
  static constexpr long double unit = 0x1p-24L + 0x1p-64L;
  // glibc 2.36 powf: < 1 ulp (0.82 ulp documented), 1 ulp ≤ 2u relative; powl likewise.
  static constexpr long double powRelative = 0x1p-23L + 0x1p-62L;
  static constexpr long double underflow = 0x1p-149L;  // float subnormal spacing
  static constexpr long double sumUnderflow = 0.0L;
  static constexpr bool flushInputs = false;
  static constexpr long double overflow = std::numeric_limits<long double>::infinity();
  static constexpr bool tracksRange = false;
  static constexpr bool flagsKinks = false;
};
// float against the __float128 truth (quad.h).
struct FloatArithmetic {
  static constexpr const char* kName = "float";
  static constexpr long double unit = 0x1p-24L + 0x1p-112L;
  // glibc 2.36 powf: < 1 ulp (0.82 documented), 1 ulp ≤ 2u relative.
  static constexpr long double powRelative = 0x1p-23L + 0x1p-110L;
  static constexpr long double underflow = 0x1p-149L;
  static constexpr long double sumUnderflow = 0.0L;
  static constexpr bool flushInputs = false;
  static constexpr long double overflow = static_cast<long double>(FLT_MAX);
  static constexpr bool tracksRange = true;
  static constexpr bool flagsKinks = true;
};
// double against the __float128 truth.
struct DoubleArithmetic {
  static constexpr const char* kName = "double";
  static constexpr long double unit = 0x1p-53L + 0x1p-112L;
  static constexpr long double powRelative = 0x1p-52L + 0x1p-110L;  // glibc pow: < 1 ulp
  static constexpr long double underflow = 0x1p-1074L;
  static constexpr long double sumUnderflow = 0.0L;
  static constexpr bool flushInputs = false;
  static constexpr long double overflow = static_cast<long double>(DBL_MAX);
  static constexpr bool tracksRange = true;
  static constexpr bool flagsKinks = true;
};
// What the specification allows GL (§2.1.1): every operation "accurate to about 1 part in 10⁵",
// pow included (LIT and POW are single operations of the fixed-function program); magnitudes up
// to 2^32 must be representable and nothing is said below, so a single-precision GL that flushes
// results and inputs below 2^-126 to zero and overflows beyond FLT_MAX meets it ("most
// single-precision floating-point formats meet these requirements").
struct GlSpecification {
  static constexpr const char* kName = "gl";
  static constexpr long double unit = 1e-5L;
  static constexpr long double powRelative = 1e-5L;
  static constexpr long double underflow = 0x1p-126L;
  static constexpr long double sumUnderflow = 0x1p-126L;
  static constexpr bool flushInputs = true;
  static constexpr long double overflow = static_cast<long double>(FLT_MAX);
  static constexpr bool tracksRange = true;
  static constexpr bool flagsKinks = true;
  // The model's own constants: GL forms cos(cutoff) by one operation on the angle (c·π/180,
  // relative 10⁻⁵: the cosine moves by |sin c|·c_rad·10⁻⁵) and one on the cosine
  // (10⁻⁵·|cos c|). A model with cosCutoffError judges every other input exact.
  static long double cosCutoffError(float cutoffDegrees);
};

template <class Exact, class Model>
struct Bound {
  Exact value;
  long double error;
  bool unstable;
  bool unbounded;

  Bound() = default;
  constexpr Bound(Exact v, long double e = 0.0L, bool u = false, bool n = false)
      : value(v), error(e), unstable(u), unbounded(n) {}
};

namespace bound_detail {
inline long double absl(long double x) { return x < 0.0L ? -x : x; }
inline long double maxl(long double a, long double b) { return a > b ? a : b; }
inline long double minl(long double a, long double b) { return a < b ? a : b; }
inline constexpr long double kInf = std::numeric_limits<long double>::infinity();
template <class E>
long double toLong(E x) {
  return static_cast<long double>(x);
}
template <class E>
long double magnitude(E x) {
  return absl(toLong(x));
}
template <class E>
bool finite(E x) {
  return x - x == E(0);  // inf − inf and NaN are NaN
}

template <class E, class M>
bool exactZero(const Bound<E, M>& a) {
  return a.value == E(0) && a.error == 0.0L && !a.unbounded;
}
template <class E, class M>
bool exactUnit(const Bound<E, M>& a) {  // exactly ±1: multiplying by it is exact
  return (a.value == E(1) || a.value == E(-1)) && a.error == 0.0L && !a.unbounded;
}
// A result of magnitude |z| with propagated error `prop` and the rounding u|z| + η: unbounded
// when it may exceed the model's largest finite value (or is not a number).
template <class M, class E>
Bound<E, M> rounded(E z, long double prop, long double extra, bool unstable, bool unbounded) {
  const long double m = magnitude(z);
  long double e = M::unit * m + (1.0L + M::unit) * prop + extra;
  if (M::tracksRange && !(m + e <= M::overflow)) {  // NaN, inf or beyond the range
    e = kInf;
    unbounded = true;
  }
  return {z, e, unstable, unbounded};
}
}  // namespace bound_detail

// z = x ± y: u|z| + (1 + u)(e_x + e_y) (+ the flush of a tiny sum); exact with an exact 0 (x + 0
// = x, §2.1.1).
template <class E, class M>
Bound<E, M> operator+(const Bound<E, M>& a, const Bound<E, M>& b) {
  const E v = a.value + b.value;
  const bool u = a.unstable || b.unstable;
  const bool n = a.unbounded || b.unbounded;
  if (bound_detail::exactZero(a)) return {v, b.error, u, n};
  if (bound_detail::exactZero(b)) return {v, a.error, u, n};
  return bound_detail::rounded<M>(v, a.error + b.error, M::sumUnderflow, u, n);
}
template <class E, class M>
Bound<E, M> operator-(const Bound<E, M>& a) {
  return {-a.value, a.error, a.unstable, a.unbounded};
}
template <class E, class M>
Bound<E, M> operator-(const Bound<E, M>& a, const Bound<E, M>& b) {
  return a + (-b);
}
// z = x·y: u|z| + (1 + u)(|x|e_y + |y|e_x + e_x e_y) + η; exact by an exact 0 (x·0 = 0 for
// finite x) or ±1 (1·x = x), §2.1.1.
template <class E, class M>
Bound<E, M> operator*(const Bound<E, M>& a, const Bound<E, M>& b) {
  using namespace bound_detail;
  const E v = a.value * b.value;
  const bool u = a.unstable || b.unstable;
  const bool n = a.unbounded || b.unbounded;
  if ((exactZero(a) && !b.unbounded) || (exactZero(b) && !a.unbounded)) return {v, 0.0L, u, n};
  if (exactUnit(a)) return {v, b.error, u, n};
  if (exactUnit(b)) return {v, a.error, u, n};
  const long double prop =
      magnitude(a.value) * b.error + magnitude(b.value) * a.error + a.error * b.error;
  return rounded<M>(v, prop, M::underflow, u, n);
}
// z = x/y: u|z| + (1 + u)(e_x + |z|e_y)/(|y| − e_y) + η; unbounded when e_y ≥ |y|.
template <class E, class M>
Bound<E, M> operator/(const Bound<E, M>& a, const Bound<E, M>& b) {
  using namespace bound_detail;
  const E v = a.value / b.value;
  const bool u = a.unstable || b.unstable;
  const bool n = a.unbounded || b.unbounded;
  if (exactUnit(b)) return {v, a.error, u, n};
  const long double margin = magnitude(b.value) - b.error;
  if (!(margin > 0.0L)) return {v, kInf, true, M::tracksRange};
  const long double prop = (a.error + magnitude(v) * b.error) / margin;
  return rounded<M>(v, prop, M::underflow, u, n);
}
template <class E, class M>
bool operator==(const Bound<E, M>& a, const Bound<E, M>& b) {
  return a.value == b.value;
}
template <class E, class M>
bool operator!=(const Bound<E, M>& a, const Bound<E, M>& b) {
  return a.value != b.value;
}
template <class E, class M>
bool operator<(const Bound<E, M>& a, const Bound<E, M>& b) {
  return a.value < b.value;
}
template <class E, class M>
bool operator>(const Bound<E, M>& a, const Bound<E, M>& b) {
  return a.value > b.value;
}
template <class E, class M>
bool operator<=(const Bound<E, M>& a, const Bound<E, M>& b) {
  return a.value <= b.value;
}
template <class E, class M>
bool operator>=(const Bound<E, M>& a, const Bound<E, M>& b) {
  return a.value >= b.value;
}

template <class E, class M>
struct ScalarOps<Bound<E, M>> {
  using B = Bound<E, M>;
  // |√x̂ − √x| ≤ min(√e, e/(√x + √max(x − e, 0))), then one rounding; unbounded below 0.
  static B sqrt(const B& x) {
    using namespace bound_detail;
    const E v = ScalarOps<E>::sqrt(x.value);
    if (!(x.value >= E(0)) || x.unbounded) return {v, kInf, true, M::tracksRange};
    const long double lv = toLong(v);
    long double prop = std::sqrt(x.error);
    const long double denominator = lv + std::sqrt(maxl(toLong(x.value) - x.error, 0.0L));
    if (denominator > 0.0L) prop = minl(prop, x.error / denominator);
    return rounded<M>(v, prop, 0.0L, x.unstable, false);
  }
  // x ≥ 0, y ≥ 0 (the equation raises max(·, 0) to a non-negative exponent). x^y is monotone in
  // x (y > 0) and in y, so over [x ± e_x] × [y ± e_y] its extremes are at the corners; then
  // pow's own relative error. An exact exponent 0 gives an exact 1 (0⁰ = 1, §2.1.1).
  static B pow(const B& x, const B& y) {
    using namespace bound_detail;
    const bool u = x.unstable || y.unstable;
    const bool n = x.unbounded || y.unbounded;
    if (y.value == E(0) && y.error == 0.0L) return {E(1), 0.0L, u, n};
    const E v = ScalarOps<E>::pow(x.value, y.value);
    if (x.unbounded || y.unbounded) return {v, kInf, u, true};
    const long double lx = toLong(x.value), ly = toLong(y.value), lv = toLong(v);
    const long double xs[2] = {maxl(lx - x.error, 0.0L), lx + x.error};
    const long double ys[2] = {maxl(ly - y.error, 0.0L), ly + y.error};
    long double prop = 0.0L;
    for (long double xc : xs)
      for (long double yc : ys) {
        const long double c = yc == 0.0L ? 1.0L : std::pow(xc, yc);
        prop = maxl(prop, absl(c - lv));
      }
    const long double m = magnitude(v);
    long double e = M::powRelative * (m + prop) + prop + M::underflow;
    bool unbounded = false;
    if (M::tracksRange && !(m + e <= M::overflow)) {
      e = kInf;
      unbounded = true;
    }
    return {v, e, u, unbounded};
  }
  // max(x, 0) and the [0, 1] clamp: monotone, non-expansive: the image of [x − e, x + e].
  static B maxZero(const B& x) {
    return monotone(
        x, [](long double t) { return t > 0.0L ? t : 0.0L; }, ScalarOps<E>::maxZero(x.value),
        false);
  }
  static B clampUnit(const B& x) {
    return monotone(
        x, [](long double t) { return t > 0.0L ? (t < 1.0L ? t : 1.0L) : 0.0L; },
        ScalarOps<E>::clampUnit(x.value), true);
  }
  // x > 0 ? a : 0: where the model's x may fall on the other side of 0, off by the whole of a:
  // a jump, flagged unstable.
  static B ifPositive(const B& x, const B& a) {
    using namespace bound_detail;
    const long double lx = toLong(x.value);
    if (!x.unbounded && lx - x.error > 0.0L && x.value > E(0)) return a;
    if (!x.unbounded && lx + x.error <= 0.0L && !(x.value > E(0)))
      return {E(0), 0.0L, x.unstable, false};
    const E v = x.value > E(0) ? a.value : E(0);
    return {v, magnitude(a.value) + a.error, true, x.unbounded || a.unbounded};
  }
  // x ≥ c ? a : 0, likewise.
  static B ifAtLeast(const B& x, const B& c, const B& a) {
    using namespace bound_detail;
    const long double d = toLong(x.value - c.value);
    const long double slack = x.error + c.error;
    const bool n = x.unbounded || c.unbounded;
    if (!n && d >= slack && x.value >= c.value)
      return {a.value, a.error, a.unstable || x.unstable || c.unstable, a.unbounded};
    if (!n && d < -slack) return {E(0), 0.0L, x.unstable || c.unstable, false};
    const E v = x.value >= c.value ? a.value : E(0);
    return {v, magnitude(a.value) + a.error, true, n || a.unbounded};
  }

 private:
  // `atOne`: the function also saturates at 1 (the clamp), not only at 0 (max).
  template <class F>
  static B monotone(const B& x, F f, E value, bool atOne) {
    using namespace bound_detail;
    const long double lx = toLong(x.value);
    const long double fx = f(lx);
    long double e = x.error;
    if (M::tracksRange && e == kInf) {
      // Any finite value or ±inf maps into f's range: the clamp bounds it (NaN is covered by
      // `unbounded`, already set upstream).
      const long double lo = f(-kInf), hi = f(kInf);
      e = maxl(hi - fx, fx - lo);
    } else {
      e = maxl(f(lx + e) - fx, fx - f(lx - e));
    }
    // Saturation within the error is a kink, not a jump: flagged where the model flags kinks.
    auto straddles = [&](long double at) { return lx - x.error < at && at < lx + x.error; };
    const bool kink =
        M::flagsKinks && x.error > 0.0L && (straddles(0.0L) || (atOne && straddles(1.0L)));
    return {value, e, x.unstable || kink, x.unbounded};
  }
};

// The setup a model sees: each value the truth's, each error what the model's arithmetic may
// have got wrong before the equation starts. `approx`: the same scene's setup in the model's own
// precision (float for FloatRounding and FloatArithmetic, double for DoubleArithmetic); each
// error is |approx − truth|, nonzero only where the model forms a constant differently (cos of
// the cutoff: Mesa's cosf of the rounded angle). A model with its own cosCutoffError
// (GlSpecification) ignores approx: every input exact, cos(cutoff) with the model's error.
// Inputs below the smallest normal get an error of their own magnitude where the model flushes
// them. Throws std::invalid_argument when the two setups differ in key or number of lights.
template <class M, class E, class A>
LightingSetup<Bound<E, M>> boundSetup(const LightingSetup<E>& truth,
                                      const LightingSetup<A>& approx);

// The model's result at one point, the truth's value with the model's bound, per channel.
template <class M = FloatRounding, class E = long double>
LitColor<Bound<E, M>> errorBound(const LightingSetup<Bound<E, M>>& setup,
                                 const glm::vec<4, float>& eyePos,
                                 const glm::vec<3, float>& eyeNormal, bool backFace) {
  using B = Bound<E, M>;
  const glm::vec<4, B> p(B(eyePos.x), B(eyePos.y), B(eyePos.z), B(eyePos.w));
  const glm::vec<3, B> n(B(eyeNormal.x), B(eyeNormal.y), B(eyeNormal.z));
  return Lighting<B>(setup).shade(p, n, backFace);
}

// The reference's float path against its long double result (bound.cpp); the __float128 truth's
// models are instantiated in quad.cpp.
extern template class Lighting<Bound<long double, FloatRounding>>;

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace bound_detail {
template <class M, class E>
Bound<E, M> input(E truth, long double approxError) {
  long double e = approxError;
  if (M::flushInputs && truth != E(0) && magnitude(truth) < 0x1p-126L)
    e = maxl(e, magnitude(truth));
  const bool unbounded = M::tracksRange && !finite(truth);
  if (unbounded) e = kInf;
  return {truth, e, false, unbounded};
}
// |approx − truth| in E; a model that tracks its range takes a non-finite input from input().
template <class M, class E, class A>
long double difference(E truth, A approx) {
  const E d = E(approx) - truth;
  if (M::tracksRange && !finite(d)) return 0.0L;
  return magnitude(d);
}
template <class M>
concept OwnCosCutoff = requires(float c) {
  M::cosCutoffError(c);
};
}  // namespace bound_detail

template <class M, class E, class A>
LightingSetup<Bound<E, M>> boundSetup(const LightingSetup<E>& truth,
                                      const LightingSetup<A>& approx) {
  using namespace bound_detail;
  if (truth.lights.size() != approx.lights.size() || !(truth.key == approx.key))
    throw std::invalid_argument("boundSetup: the truth's and the model's setups differ");
  auto perValue = [](E t, A a) {
    if constexpr (OwnCosCutoff<M>)
      return input<M>(t, 0.0L);
    else
      return input<M>(t, difference<M>(t, a));
  };
  LightingSetup<Bound<E, M>> b = convertSetup<Bound<E, M>>(perValue, truth, approx);
  if constexpr (OwnCosCutoff<M>) {
    for (std::size_t i = 0; i < b.lights.size(); ++i) {
      const float cutoff = static_cast<float>(toLong(truth.lights[i].spotCutoff));
      b.lights[i].spotCosCutoff.error = M::cosCutoffError(cutoff);
    }
  }
  return b;
}

}  // namespace lightlab::reference
