// The truth for the GL pipeline: the lighting equation (lighting.h) evaluated in __float128
// (GCC's libquadmath, 113-bit significand), so that long double, double and float all have a
// measurable error. And QuadBound<Model>, a running error analysis in the spirit of pbrt's
// gamma(n) whose value is that truth: the same code, every operation carrying a bound on how far
// an arithmetic `Model` (float, double, or GL's "1 part in 10⁵", §2.1.1) can be from it.
//
// docs/error-bounds.md derives every rule and the condition numbers they add up to.
#pragma once

#include "reference/lighting.h"
#include "reference/lighting_setup.h"

#include <glm/glm.hpp>

#include <cfloat>
#include <cstddef>
#include <limits>
#include <string>

namespace lightlab::reference {

using Quad = __float128;

// + − × ÷ are the compiler's (correctly rounded, round to nearest); these call libquadmath.
template <>
struct ScalarOps<Quad> {
  static Quad sqrt(Quad x);
  // 0⁰ = 1 (§2.1.1, and the exponent-0 case of §2.14.1); powq(x, 0) is 1 for every x as well.
  static Quad pow(Quad x, Quad y);
  static Quad maxZero(Quad x) { return x > Quad(0) ? x : Quad(0); }
  static Quad clampUnit(Quad x) { return x > Quad(0) ? (x < Quad(1) ? x : Quad(1)) : Quad(0); }
  static Quad ifPositive(Quad x, Quad a) { return x > Quad(0) ? a : Quad(0); }
  static Quad ifAtLeast(Quad x, Quad c, Quad a) { return x >= c ? a : Quad(0); }
};

// cos(cutoff) exactly (to 113 bits): cos(c·π/180), 0 at 90° (cos(π/2) = 0, where the rounded
// π/2 would give 1e-34), the cosine itself beyond 90 (180: −1, never used: no spot).
template <>
Quad spotCosCutoff<Quad>(float cutoffDegrees);

// Conversions for reports: the nearest long double (64-bit significand) and a decimal string.
std::string toString(Quad x, int significantDigits = 36);
bool isFinite(Quad x);
Quad quadAbs(Quad x);

// The setup GL holds (every value a float) widened exactly to T; cos(cutoff) is recomputed in T
// (spotCosCutoff<T>), the one constant the float path forms differently (Mesa's cosf).
template <class T>
LightingSetup<T> widenSetup(const LightingSetup<float>& f) {
  LightingSetup<T> s;
  s.key = f.key;
  for (const LightEye<float>& l : f.lights) s.lights.push_back(convertLight<T>(l));
  auto v4 = [](const glm::vec4& c) { return glm::vec<4, T>(T(c.x), T(c.y), T(c.z), T(c.w)); };
  auto material = [&](const MaterialT<float>& m) {
    MaterialT<T> r;
    r.ambient = v4(m.ambient);
    r.diffuse = v4(m.diffuse);
    r.specular = v4(m.specular);
    r.emission = v4(m.emission);
    r.shininess = T(m.shininess);
    return r;
  };
  s.front = material(f.front);
  s.back = material(f.back);
  s.sceneAmbient = v4(f.sceneAmbient);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Arithmetic models. unit: the relative error of one + − × ÷ √ (u); powRelative: pow's own
// relative error; underflow: the absolute error a product, quotient or pow may add (gradual
// underflow: the subnormal spacing; flush to zero: the smallest normal); sumUnderflow: the same
// for a sum (0 with gradual underflow, where a tiny sum is exact); flushInputs: inputs below the
// smallest normal may be read as 0; overflow: beyond it a result may be ±inf, and the model
// bounds nothing downstream. Each unit includes 2^-112 for the truth's own rounding (the bound is
// on |model − Quad|, not on |model − exact|).
struct FloatArithmetic {
  static constexpr const char* kName = "float";
  static constexpr long double unit = 0x1p-24L + 0x1p-112L;
  // glibc 2.36 powf: < 1 ulp (0.82 documented), 1 ulp ≤ 2u relative.
  static constexpr long double powRelative = 0x1p-23L + 0x1p-110L;
  static constexpr long double underflow = 0x1p-149L;
  static constexpr long double sumUnderflow = 0.0L;
  static constexpr bool flushInputs = false;
  static constexpr long double overflow = static_cast<long double>(FLT_MAX);
};
struct DoubleArithmetic {
  static constexpr const char* kName = "double";
  static constexpr long double unit = 0x1p-53L + 0x1p-112L;
  static constexpr long double powRelative = 0x1p-52L + 0x1p-110L;  // glibc pow: < 1 ulp
  static constexpr long double underflow = 0x1p-1074L;
  static constexpr long double sumUnderflow = 0.0L;
  static constexpr bool flushInputs = false;
  static constexpr long double overflow = static_cast<long double>(DBL_MAX);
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
};

// value: the expression in __float128 (bit-identical to Lighting<Quad> on the same inputs);
// error ≥ |model − value|, +inf when the model bounds nothing; unstable: a discontinuity (f_i at
// n·VP = 0, the spot cone, a saturating clamp) lies within the error; unbounded: some operation
// upstream left the model's range (overflow, a divisor or square root that may reach 0, NaN).
template <class Model>
struct QuadBound {
  Quad value;
  long double error;
  bool unstable;
  bool unbounded;

  QuadBound() = default;
  QuadBound(Quad v, long double e = 0.0L, bool u = false, bool n = false)
      : value(v), error(e), unstable(u), unbounded(n) {}
};

namespace quad_detail {
inline long double absl(long double x) { return x < 0.0L ? -x : x; }
inline long double maxl(long double a, long double b) { return a > b ? a : b; }
inline long double minl(long double a, long double b) { return a < b ? a : b; }
inline long double toLong(Quad x) { return static_cast<long double>(x); }
inline long double magnitude(Quad x) { return absl(toLong(x)); }
inline constexpr long double kInf = std::numeric_limits<long double>::infinity();

template <class M>
bool exactZero(const QuadBound<M>& a) {
  return a.value == Quad(0) && a.error == 0.0L && !a.unbounded;
}
template <class M>
bool exactUnit(const QuadBound<M>& a) {
  return (a.value == Quad(1) || a.value == Quad(-1)) && a.error == 0.0L && !a.unbounded;
}
// A result of magnitude |z| with propagated error `prop` and the rounding u|z| + η: unbounded
// when it may exceed the model's largest finite value (or is not a number).
template <class M>
QuadBound<M> rounded(Quad z, long double prop, long double extra, bool unstable, bool unbounded) {
  const long double m = magnitude(z);
  long double e = M::unit * m + (1.0L + M::unit) * prop + extra;
  if (!(m + e <= M::overflow)) {  // NaN, inf or beyond the range
    e = kInf;
    unbounded = true;
  }
  return {z, e, unstable, unbounded};
}
}  // namespace quad_detail

// z = x ± y: u|z| + (1 + u)(e_x + e_y) (+ the flush of a tiny sum); exact with an exact 0 (x + 0
// = x, §2.1.1).
template <class M>
QuadBound<M> operator+(const QuadBound<M>& a, const QuadBound<M>& b) {
  const Quad v = a.value + b.value;
  const bool u = a.unstable || b.unstable;
  const bool n = a.unbounded || b.unbounded;
  if (quad_detail::exactZero(a)) return {v, b.error, u, n};
  if (quad_detail::exactZero(b)) return {v, a.error, u, n};
  return quad_detail::rounded<M>(v, a.error + b.error, M::sumUnderflow, u, n);
}
template <class M>
QuadBound<M> operator-(const QuadBound<M>& a) {
  return {-a.value, a.error, a.unstable, a.unbounded};
}
template <class M>
QuadBound<M> operator-(const QuadBound<M>& a, const QuadBound<M>& b) {
  return a + (-b);
}
// z = x·y: u|z| + (1 + u)(|x|e_y + |y|e_x + e_x e_y) + η; exact by an exact 0 (x·0 = 0 for
// finite x) or ±1 (1·x = x), §2.1.1.
template <class M>
QuadBound<M> operator*(const QuadBound<M>& a, const QuadBound<M>& b) {
  using namespace quad_detail;
  const Quad v = a.value * b.value;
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
template <class M>
QuadBound<M> operator/(const QuadBound<M>& a, const QuadBound<M>& b) {
  using namespace quad_detail;
  const Quad v = a.value / b.value;
  const bool u = a.unstable || b.unstable;
  const bool n = a.unbounded || b.unbounded;
  if (exactUnit(b)) return {v, a.error, u, n};
  const long double margin = magnitude(b.value) - b.error;
  if (!(margin > 0.0L)) return {v, kInf, true, true};
  const long double prop = (a.error + magnitude(v) * b.error) / margin;
  return rounded<M>(v, prop, M::underflow, u, n);
}
template <class M>
bool operator==(const QuadBound<M>& a, const QuadBound<M>& b) {
  return a.value == b.value;
}
template <class M>
bool operator!=(const QuadBound<M>& a, const QuadBound<M>& b) {
  return a.value != b.value;
}
template <class M>
bool operator<(const QuadBound<M>& a, const QuadBound<M>& b) {
  return a.value < b.value;
}
template <class M>
bool operator>(const QuadBound<M>& a, const QuadBound<M>& b) {
  return a.value > b.value;
}
template <class M>
bool operator<=(const QuadBound<M>& a, const QuadBound<M>& b) {
  return a.value <= b.value;
}
template <class M>
bool operator>=(const QuadBound<M>& a, const QuadBound<M>& b) {
  return a.value >= b.value;
}

template <class M>
struct ScalarOps<QuadBound<M>> {
  using B = QuadBound<M>;
  // |√x̂ − √x| ≤ min(√e, e/(√x + √max(x − e, 0))), then one rounding; unbounded below 0.
  static B sqrt(const B& x) {
    using namespace quad_detail;
    const Quad v = ScalarOps<Quad>::sqrt(x.value);
    if (!(x.value >= Quad(0)) || x.unbounded) return {v, kInf, true, true};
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
    using namespace quad_detail;
    const bool u = x.unstable || y.unstable;
    const bool n = x.unbounded || y.unbounded;
    if (y.value == Quad(0) && y.error == 0.0L) return {Quad(1), 0.0L, u, n};
    const Quad v = ScalarOps<Quad>::pow(x.value, y.value);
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
    if (!(m + e <= M::overflow)) {
      e = kInf;
      unbounded = true;
    }
    return {v, e, u, unbounded};
  }
  // max(x, 0) and the [0, 1] clamp: monotone, non-expansive: the image of [x − e, x + e].
  static B maxZero(const B& x) {
    return monotone(
        x, [](long double t) { return t > 0.0L ? t : 0.0L; }, ScalarOps<Quad>::maxZero(x.value),
        false);
  }
  static B clampUnit(const B& x) {
    return monotone(
        x, [](long double t) { return t > 0.0L ? (t < 1.0L ? t : 1.0L) : 0.0L; },
        ScalarOps<Quad>::clampUnit(x.value), true);
  }
  // x > 0 ? a : 0: where the model's x may fall on the other side of 0, off by the whole of a.
  static B ifPositive(const B& x, const B& a) {
    using namespace quad_detail;
    const long double lx = toLong(x.value);
    if (!x.unbounded && lx - x.error > 0.0L && x.value > Quad(0)) return a;
    if (!x.unbounded && lx + x.error <= 0.0L && !(x.value > Quad(0)))
      return {Quad(0), 0.0L, x.unstable, false};
    const Quad v = x.value > Quad(0) ? a.value : Quad(0);
    return {v, magnitude(a.value) + a.error, true, x.unbounded || a.unbounded};
  }
  // x ≥ c ? a : 0, likewise.
  static B ifAtLeast(const B& x, const B& c, const B& a) {
    using namespace quad_detail;
    const long double d = toLong(x.value - c.value);
    const long double slack = x.error + c.error;
    const bool n = x.unbounded || c.unbounded;
    if (!n && d >= slack && x.value >= c.value)
      return {a.value, a.error, a.unstable || x.unstable || c.unstable, a.unbounded};
    if (!n && d < -slack) return {Quad(0), 0.0L, x.unstable || c.unstable, false};
    const Quad v = x.value >= c.value ? a.value : Quad(0);
    return {v, magnitude(a.value) + a.error, true, n || a.unbounded};
  }

 private:
  // `atOne`: the function also saturates at 1 (the clamp), not only at 0 (max).
  template <class F>
  static B monotone(const B& x, F f, Quad value, bool atOne) {
    using namespace quad_detail;
    const long double lx = toLong(x.value);
    const long double fx = f(lx);
    long double e = x.error;
    if (e == kInf) {
      // Any finite value or ±inf maps into f's range: the clamp bounds it (NaN is covered by
      // `unbounded`, already set upstream).
      const long double lo = f(-kInf), hi = f(kInf);
      e = maxl(hi - fx, fx - lo);
    } else {
      e = maxl(f(lx + e) - fx, fx - f(lx - e));
    }
    // Saturation within the error is a kink, not a jump: flagged, as the design's unstable pixels.
    auto straddles = [&](long double at) { return lx - x.error < at && at < lx + x.error; };
    const bool kink = x.error > 0.0L && (straddles(0.0L) || (atOne && straddles(1.0L)));
    return {value, e, x.unstable || kink, x.unbounded};
  }
};

// The setup a model sees: each value the truth's, each error what the model's arithmetic may
// have got wrong before the equation starts. `approx`: the setup in the model's own precision
// (float for FloatArithmetic, double for DoubleArithmetic; its cos(cutoff) is the only value that
// differs from the truth's); GlSpecification ignores it and allows one operation on the angle
// (c·π/180) and one on the cosine: 10⁻⁵·(c_rad·|sin c| + |cos c|). Inputs below the smallest
// normal get an error of their own magnitude where the model flushes them.
template <class M, class A>
LightingSetup<QuadBound<M>> quadBoundSetup(const LightingSetup<Quad>& truth,
                                           const LightingSetup<A>& approx);

// The eye-space normal as GL uses it: as given, or normalized (GL_NORMALIZE: DP3, RSQ, MUL).
template <class T>
glm::vec<3, T> glNormal(const glm::vec<3, T>& n, bool normalize) {
  return normalize ? lighting_detail::normalizeGpu(n) : n;
}

// The eye-space position GL computes from an object-space vertex: the vertex program's MUL/MAD
// chain over the modelview's columns, ((x·c0 + y·c1) + z·c2) + c3 (transform.h).
template <class T>
glm::vec<4, T> eyeFromObjectPosition(const glm::mat4& m, const glm::vec3& v) {
  glm::vec<4, T> r;
  for (int i = 0; i < 4; ++i) {
    T s = T(v.x) * T(m[0][i]);
    s = s + T(v.y) * T(m[1][i]);
    s = s + T(v.z) * T(m[2][i]);
    s = s + T(m[3][i]);
    r[i] = s;
  }
  return r;
}

extern template class Lighting<Quad>;
extern template class Lighting<QuadBound<FloatArithmetic>>;
extern template class Lighting<QuadBound<DoubleArithmetic>>;
extern template class Lighting<QuadBound<GlSpecification>>;

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace quad_detail {
template <class M>
QuadBound<M> input(Quad truth, long double approxError) {
  long double e = approxError;
  if (M::flushInputs && truth != Quad(0) && magnitude(truth) < 0x1p-126L)
    e = maxl(e, magnitude(truth));
  bool unbounded = !isFinite(truth);
  if (unbounded) e = kInf;
  return {truth, e, false, unbounded};
}
long double glCosCutoffError(float cutoffDegrees);
}  // namespace quad_detail

template <class M, class A>
LightingSetup<QuadBound<M>> quadBoundSetup(const LightingSetup<Quad>& truth,
                                           const LightingSetup<A>& approx) {
  using B = QuadBound<M>;
  using namespace quad_detail;
  auto s = [](Quad t, A a) {
    const Quad d = Quad(a) - t;
    long double e = isFinite(d) ? magnitude(d) : 0.0L;
    return input<M>(t, e);
  };
  auto exact = [](Quad t) { return input<M>(t, 0.0L); };
  auto v3 = [&](const glm::vec<3, Quad>& t) {
    return glm::vec<3, B>(exact(t.x), exact(t.y), exact(t.z));
  };
  auto v4 = [&](const glm::vec<4, Quad>& t) {
    return glm::vec<4, B>(exact(t.x), exact(t.y), exact(t.z), exact(t.w));
  };
  auto material = [&](const MaterialT<Quad>& t) {
    MaterialT<B> m;
    m.ambient = v4(t.ambient);
    m.diffuse = v4(t.diffuse);
    m.specular = v4(t.specular);
    m.emission = v4(t.emission);
    m.shininess = exact(t.shininess);
    return m;
  };
  LightingSetup<B> b;
  b.key = truth.key;
  for (std::size_t i = 0; i < truth.lights.size(); ++i) {
    const LightEye<Quad>& t = truth.lights[i];
    LightEye<B> l;
    l.position = v4(t.position);
    l.spotDirection = v3(t.spotDirection);
    l.ambient = v4(t.ambient);
    l.diffuse = v4(t.diffuse);
    l.specular = v4(t.specular);
    l.spotExponent = exact(t.spotExponent);
    l.spotCutoff = exact(t.spotCutoff);
    if constexpr (M::flushInputs) {
      B c = exact(t.spotCosCutoff);
      c.error = glCosCutoffError(static_cast<float>(static_cast<long double>(t.spotCutoff)));
      l.spotCosCutoff = c;
    } else {
      l.spotCosCutoff = s(t.spotCosCutoff, approx.lights.at(i).spotCosCutoff);
    }
    l.attenuation = v3(t.attenuation);
    b.lights.push_back(l);
  }
  b.front = material(truth.front);
  b.back = material(truth.back);
  b.sceneAmbient = v4(truth.sceneAmbient);
  return b;
}

}  // namespace lightlab::reference
