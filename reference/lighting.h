// The lighting equation of the OpenGL 2.1 specification, §2.14.1 (pp. 62–64), complete, for
// any scalar T (float, double, long double; a new type specializes ScalarOps below).
//
// The float path mirrors Mesa 22.3's fixed-function vertex program (ffvertex_prog.c and the
// CPU-side constants of light.c / prog_statevars.c; facts in shared/LLVMPIPE.md): normalize as
// dot, 1/sqrt, multiply; three-term dots summed ((z·z' + y·y') + x·x'); products of light and
// material colours formed first (STATE_LIGHTPROD); VP = P − V normalized by 1/sqrt;
// attenuation 1 / (k · (r·d, d, d²)) with d = sqrt(VP·VP), d² = VP·VP and r·d = (1/d)·d ≈ 1
// (measured, see distanceAttenuation); per light ambient, then diffuse,
// then specular; multiply and add never fused (the build uses -ffp-contract=off). The same
// code in long double is the truth the float path and GL are judged against.
//
// Specialized on the LightingKey: each light runs a kernel compiled for its kind (directional
// or positional, spot, attenuated) and the global switches (local viewer, specular present),
// chosen once when a Lighting<T> is built; terms the key rules out are not computed.
// shadeGeneric evaluates every term and decides at run time from the light values; in float it
// is bit-identical to the specialized path (tests/unit/reference_random_test.cpp).
//
// Bounded<Model> runs the same code as a running error analysis: the exact value (long double)
// and a bound on |float − exact| (docs/lighting.md derives each rule).
#pragma once

#include "reference/lighting_setup.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace lightlab::reference {

template <class T>
struct LitColor {
  glm::vec<4, T> primary, secondary;  // clamped to [0, 1], as GL's vertex colours
};

// One light's terms at one point, unclamped. attenuation: the distance factor att_i (1 for a
// directional or unattenuated light); spot: spot_i; nDotL: n·VP (raw, may be negative); nDotH:
// n·ĥ (raw); specularPower: f_i (n ⊙ ĥ)^s. ambient/diffuse/specular: what the light adds to the
// colour sums (rgb; alpha 0).
template <class T>
struct LightTerms {
  T attenuation, spot, nDotL, nDotH, specularPower;
  glm::vec<4, T> ambient, diffuse, specular;
};

template <class T>
struct Terms {
  glm::vec<4, T> emission, sceneAmbient;  // e_cm and a_cm·a_cs (rgb; alpha 0)
  std::vector<LightTerms<T>> lights;      // same order as LightingSetup::lights
  LitColor<T> result;                     // equal to shade()
};

// The scalar operations the equation uses, and nothing else: + − × ÷ and comparisons on T,
// plus these. Specialize for a new scalar type (e.g. __float128 with sqrtq/powq).
template <class T>
struct ScalarOps {
  static T sqrt(T x) {
    using std::sqrt;
    return sqrt(x);
  }
  // (n ⊙ ĥ)^s with 0⁰ = 1 (§2.14.1, p. 63: the exponent-0 case); std::pow agrees (C99 F.9.4.4).
  static T pow(T x, T y) {
    using std::pow;
    return y == T(0) ? T(1) : pow(x, y);
  }
  static T maxZero(T x) { return x > T(0) ? x : T(0); }  // the ⊙ operator: max(dot, 0)
  // The [0, 1] clamp of the lit colours (§2.14.6, Clamping or Masking); −0 and NaN give +0.
  static T clampUnit(T x) { return x > T(0) ? (x < T(1) ? x : T(1)) : T(0); }
  static T ifPositive(T x, T a) { return x > T(0) ? a : T(0); }    // f_i switch
  static T ifAtLeast(T x, T c, T a) { return x >= c ? a : T(0); }  // spot cone test
};

namespace lighting_detail {

template <class T>
using V3 = glm::vec<3, T>;

// DP3 as llvmpipe sums it: ((z·z' + y·y') + x·x') (LLVMPIPE.md; measured bit-exact).
// softpipe sums ((x·x' + y·y') + z·z') (measured; docs/lighting.md).
template <class T>
T dotGpu(const V3<T>& a, const V3<T>& b) {
  return (a.z * b.z + a.y * b.y) + a.x * b.x;
}
// Mesa's CPU-side LEN_SQUARED_3FV / DOT3: (x·x' + y·y') + z·z' (macros.h).
template <class T>
T dotCpu(const V3<T>& a, const V3<T>& b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
// RSQ: 1/sqrt, two IEEE roundings (llvmpipe's lp_build_rsqrt; Mesa's INV_SQRTF on the CPU).
template <class T>
T rsqrt(T x) {
  return T(1) / ScalarOps<T>::sqrt(x);
}
template <class T>
V3<T> scale(const V3<T>& v, T s) {
  return V3<T>(v.x * s, v.y * s, v.z * s);
}
// emit_normalize_vec3: DP3, RSQ, MUL.
template <class T>
V3<T> normalizeGpu(const V3<T>& v) {
  return scale(v, rsqrt(dotGpu(v, v)));
}
// NORMALIZE_3FV (CPU constants): a zero vector stays zero.
template <class T>
V3<T> normalizeCpu(const V3<T>& v) {
  const T len = dotCpu(v, v);
  if (len == T(0)) return v;
  return scale(v, rsqrt(len));
}
template <class T>
V3<T> sub(const V3<T>& a, const V3<T>& b) {
  return V3<T>(a.x - b.x, a.y - b.y, a.z - b.z);
}
template <class T>
V3<T> neg(const V3<T>& a) {
  return V3<T>(-a.x, -a.y, -a.z);
}
// c = f·p + c per channel: MAD as a separate multiply and add.
template <class T>
void mad(V3<T>& c, T f, const V3<T>& p) {
  c.x = f * p.x + c.x;
  c.y = f * p.y + c.y;
  c.z = f * p.z + c.z;
}
template <class T>
void add(V3<T>& c, const V3<T>& p) {  // ADD col0, ambient, col0
  c.x = p.x + c.x;
  c.y = p.y + c.y;
  c.z = p.z + c.z;
}
template <class T>
V3<T> mul(const V3<T>& a, const V3<T>& b) {
  return V3<T>(a.x * b.x, a.y * b.y, a.z * b.z);
}
template <class T>
V3<T> rgb(const glm::vec<4, T>& c) {
  return V3<T>(c.x, c.y, c.z);
}

}  // namespace lighting_detail

// What a light's kernel computes, from its LightKey (Mesa: light_eyepos3_is_zero,
// light_spotcutoff_is_180, light_attenuated).
enum class LightKind : std::uint8_t {
  Directional,
  DirectionalSpot,
  Positional,
  PositionalAttenuated,
  PositionalSpot,
  PositionalSpotAttenuated,
};

constexpr LightKind lightKind(const scene::LightKey& k) {
  if (!k.positional) return k.spot ? LightKind::DirectionalSpot : LightKind::Directional;
  if (k.spot) return k.attenuated ? LightKind::PositionalSpotAttenuated : LightKind::PositionalSpot;
  return k.attenuated ? LightKind::PositionalAttenuated : LightKind::Positional;
}
constexpr bool isPositional(LightKind k) {
  return k != LightKind::Directional && k != LightKind::DirectionalSpot;
}
constexpr bool isSpot(LightKind k) {
  return k == LightKind::DirectionalSpot || k == LightKind::PositionalSpot ||
         k == LightKind::PositionalSpotAttenuated;
}
constexpr bool isAttenuated(LightKind k) {
  return k == LightKind::PositionalAttenuated || k == LightKind::PositionalSpotAttenuated;
}

// One light, with every constant GL computes on the CPU already formed.
template <class T>
struct CompiledLight {
  LightKind kind = LightKind::Directional;       // from the key: what the kernel computes
  LightKind valueKind = LightKind::Directional;  // from the values: what shadeGeneric decides
  lighting_detail::V3<T> position;               // P_pli / w (light.c: wInv = 1/w, then multiply)
  lighting_detail::V3<T> direction;      // w = 0: normalize(P) (STATE_LIGHT_POSITION_NORMALIZED)
  lighting_detail::V3<T> halfInfinite;   // w = 0, infinite viewer: normalize(VP + (0,0,1))
  lighting_detail::V3<T> spotDirection;  // ŝ_dli = normalize(s_dli) (_NormSpotDirection)
  lighting_detail::V3<T> k;              // k0, k1, k2
  T cosCutoff{}, spotExponent{};
  T directionalSpot{};  // w = 0 spot: spot_i is the same at every vertex
  struct Products {
    lighting_detail::V3<T> ambient, diffuse, specular;  // a_cli·a_cm, d_cli·d_cm, s_cli·s_cm
  };
  std::array<Products, 2> side;       // front, back
  std::array<bool, 2> hasSpecular{};  // the specular product is non-zero (front, back)
};

template <class T>
struct CompiledSide {
  lighting_detail::V3<T> emission, sceneAmbient;  // e_cm, a_cm·a_cs (for terms())
  lighting_detail::V3<T> sceneColor;              // a_cs·a_cm + e_cm (STATE_LIGHTMODEL_SCENECOLOR)
  T alpha{};                                      // d_cm alpha, clamped
  T shininess{};                                  // s_rm
};

// The equation compiled for one setup: build once per object, shade every vertex.
template <class T>
class Lighting {
 public:
  // Throws std::invalid_argument when setup.key disagrees with setup.lights (count, or a light's
  // kind, or key.specular false while some specular product is non-zero), or more than 8 lights.
  explicit Lighting(const LightingSetup<T>& setup);

  // eyePos: eye-space vertex (w may be != 1); eyeNormal: as GL uses it (transformed,
  // rescaled/normalized per the key); backFace: two-sided lighting's back colour.
  LitColor<T> shade(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                    bool backFace) const;
  // Every term evaluated, kinds decided from the light values at run time.
  LitColor<T> shadeGeneric(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                           bool backFace) const;
  Terms<T> terms(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                 bool backFace) const;

  const scene::LightingKey& key() const { return key_; }
  std::size_t lightCount() const { return count_; }
  // The compiled constants, for kernels that evaluate the same equation over batches
  // (reference/fast_lighting.h): light i in GL order, side 0 front, 1 back.
  const CompiledLight<T>& compiledLight(std::size_t i) const { return lights_[i]; }
  const CompiledSide<T>& compiledSide(int side) const {
    return sides_[static_cast<std::size_t>(side)];
  }

 private:
  using V3 = lighting_detail::V3<T>;
  struct Vertex {
    V3 position;  // V, dehomogenized
    V3 normal;    // n, or −n for a two-sided back face
    V3 eyeHat;    // normalize(V): local viewer
    int side = 0;
  };
  using Kernel = void (*)(const CompiledLight<T>&, const CompiledSide<T>&, const Vertex&, V3& col0,
                          V3& specular);
  template <LightKind K, bool LocalViewer, bool Specular>
  static void kernel(const CompiledLight<T>& light, const CompiledSide<T>& side, const Vertex& v,
                     V3& col0, V3& specular);
  static Kernel pick(LightKind kind, bool localViewer, bool specular);
  template <bool Record>
  LitColor<T> generic(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal, bool backFace,
                      Terms<T>* terms) const;
  Vertex vertex(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal, bool backFace,
                bool needEyeHat) const;
  LitColor<T> finish(const V3& col0, const V3& col1, int side) const;

  scene::LightingKey key_;
  std::size_t count_ = 0;
  std::array<CompiledLight<T>, scene::kMaxLights> lights_{};
  std::array<Kernel, scene::kMaxLights> kernels_{};
  std::array<CompiledSide<T>, 2> sides_{};
};

// The interface of one call (builds the Lighting<T>; use Lighting<T> for many vertices).
template <class T>
LitColor<T> shade(const LightingSetup<T>& setup, const glm::vec<4, T>& eyePos,
                  const glm::vec<3, T>& eyeNormal, bool backFace) {
  return Lighting<T>(setup).shade(eyePos, eyeNormal, backFace);
}
template <class T>
LitColor<T> shadeGeneric(const LightingSetup<T>& setup, const glm::vec<4, T>& eyePos,
                         const glm::vec<3, T>& eyeNormal, bool backFace) {
  return Lighting<T>(setup).shadeGeneric(eyePos, eyeNormal, backFace);
}
template <class T>
Terms<T> terms(const LightingSetup<T>& setup, const glm::vec<4, T>& eyePos,
               const glm::vec<3, T>& eyeNormal, bool backFace) {
  return Lighting<T>(setup).terms(eyePos, eyeNormal, backFace);
}

// ---------------------------------------------------------------------------------------------
// Running error analysis (docs/lighting.md, "Error bound"). A Bounded value is the exact
// expression evaluated in long double, an absolute bound on how far the float evaluation of the
// same code on the same float inputs can be from it, and whether a discontinuity (f_i at
// n·VP = 0, the spot cone edge) lies inside that bound. Model gives the arithmetic judged:
//   unit        bound on the relative rounding error of + − × ÷ sqrt (u)
//   powRelative bound on pow's relative error beyond its inputs' errors
//   underflow   absolute error a product, quotient or pow may add by underflowing
struct FloatRounding {
  // float (u = 2^-24), plus the long double truth's own 2^-64 so that the bound holds for
  // |float − long double| and not only |float − exact|.
  static constexpr long double unit = 0x1p-24L + 0x1p-64L;
  // glibc 2.36 powf: < 1 ulp (0.82 ulp documented), 1 ulp ≤ 2u relative; powl likewise.
  static constexpr long double powRelative = 0x1p-23L + 0x1p-62L;
  static constexpr long double underflow = 0x1p-149L;  // float subnormal spacing
};

template <class Model>
struct Bounded {
  long double value;
  long double error;
  bool unstable;

  Bounded() = default;
  constexpr Bounded(long double v, long double e = 0.0L, bool u = false)
      : value(v), error(e), unstable(u) {}
};

namespace bounded_detail {
inline long double absl(long double x) { return x < 0.0L ? -x : x; }
inline long double maxl(long double a, long double b) { return a > b ? a : b; }
inline long double minl(long double a, long double b) { return a < b ? a : b; }
template <class M>
bool exactZero(const Bounded<M>& a) {
  return a.value == 0.0L && a.error == 0.0L;
}
template <class M>
bool exactUnit(const Bounded<M>& a) {  // exactly ±1: multiplying by it is exact
  return (a.value == 1.0L || a.value == -1.0L) && a.error == 0.0L;
}
// Error of a monotone non-expansive f (max, min, clamp) on [x − e, x + e].
template <class F>
long double monotoneError(F f, long double x, long double e) {
  const long double fx = f(x);
  return maxl(f(x + e) - fx, fx - f(x - e));
}
}  // namespace bounded_detail

// z = x ± y: |ẑ − z| ≤ u|z| + (1 + u)(e_x + e_y); exact when an operand is an exact 0.
template <class M>
Bounded<M> operator+(const Bounded<M>& a, const Bounded<M>& b) {
  using namespace bounded_detail;
  const long double v = a.value + b.value;
  const bool u = a.unstable || b.unstable;
  if (exactZero(a)) return {v, b.error, u};
  if (exactZero(b)) return {v, a.error, u};
  return {v, M::unit * absl(v) + (1.0L + M::unit) * (a.error + b.error), u};
}
template <class M>
Bounded<M> operator-(const Bounded<M>& a) {
  return {-a.value, a.error, a.unstable};
}
template <class M>
Bounded<M> operator-(const Bounded<M>& a, const Bounded<M>& b) {
  return a + (-b);
}
// z = x·y: |ẑ − z| ≤ u|z| + (1 + u)(|x|e_y + |y|e_x + e_x e_y) + η; exact by an exact 0 or ±1.
template <class M>
Bounded<M> operator*(const Bounded<M>& a, const Bounded<M>& b) {
  using namespace bounded_detail;
  const long double v = a.value * b.value;
  const bool u = a.unstable || b.unstable;
  if (exactZero(a) || exactZero(b)) return {v, 0.0L, u};
  if (exactUnit(a)) return {v, b.error, u};
  if (exactUnit(b)) return {v, a.error, u};
  const long double prop = absl(a.value) * b.error + absl(b.value) * a.error + a.error * b.error;
  return {v, M::unit * absl(v) + (1.0L + M::unit) * prop + M::underflow, u};
}
// z = x/y: |ẑ − z| ≤ u|z| + (1 + u)(e_x + |z|e_y)/(|y| − e_y) + η, unbounded when e_y ≥ |y|.
template <class M>
Bounded<M> operator/(const Bounded<M>& a, const Bounded<M>& b) {
  using namespace bounded_detail;
  const long double v = a.value / b.value;
  const bool u = a.unstable || b.unstable;
  if (exactUnit(b)) return {v, a.error, u};
  const long double margin = absl(b.value) - b.error;
  if (!(margin > 0.0L)) return {v, std::numeric_limits<long double>::infinity(), true};
  const long double prop = (a.error + absl(v) * b.error) / margin;
  return {v, M::unit * absl(v) + (1.0L + M::unit) * prop + M::underflow, u};
}
template <class M>
bool operator==(const Bounded<M>& a, const Bounded<M>& b) {
  return a.value == b.value;
}
template <class M>
bool operator!=(const Bounded<M>& a, const Bounded<M>& b) {
  return a.value != b.value;
}
template <class M>
bool operator<(const Bounded<M>& a, const Bounded<M>& b) {
  return a.value < b.value;
}
template <class M>
bool operator>(const Bounded<M>& a, const Bounded<M>& b) {
  return a.value > b.value;
}
template <class M>
bool operator<=(const Bounded<M>& a, const Bounded<M>& b) {
  return a.value <= b.value;
}
template <class M>
bool operator>=(const Bounded<M>& a, const Bounded<M>& b) {
  return a.value >= b.value;
}

template <class M>
struct ScalarOps<Bounded<M>> {
  using B = Bounded<M>;
  // |√x̂ − √x| ≤ min(√e, e / (√x + √max(x − e, 0))), then one rounding.
  static B sqrt(const B& x) {
    using namespace bounded_detail;
    const long double v = std::sqrt(x.value);
    if (!(x.value >= 0.0L)) return {v, std::numeric_limits<long double>::infinity(), true};
    long double prop = std::sqrt(x.error);
    const long double denominator = v + std::sqrt(maxl(x.value - x.error, 0.0L));
    if (denominator > 0.0L) prop = minl(prop, x.error / denominator);
    return {v, M::unit * v + (1.0L + M::unit) * prop, x.unstable};
  }
  // x ≥ 0, y ≥ 0. x^y is monotone in x (y > 0) and in y, so over the box [x ± e_x] × [y ± e_y]
  // its extremes are at the corners; then pow's own relative error. y = 0 exactly: 1 (0⁰ = 1).
  static B pow(const B& x, const B& y) {
    using namespace bounded_detail;
    const bool u = x.unstable || y.unstable;
    if (y.value == 0.0L && y.error == 0.0L) return {1.0L, 0.0L, u};
    const long double v = std::pow(x.value, y.value);
    const long double xs[2] = {maxl(x.value - x.error, 0.0L), x.value + x.error};
    const long double ys[2] = {maxl(y.value - y.error, 0.0L), y.value + y.error};
    long double prop = 0.0L;
    for (long double xc : xs)
      for (long double yc : ys) {
        const long double c = yc == 0.0L ? 1.0L : std::pow(xc, yc);
        prop = maxl(prop, absl(c - v));
      }
    return {v, M::powRelative * (absl(v) + prop) + prop + M::underflow, u};
  }
  static B maxZero(const B& x) {
    auto f = [](long double t) { return t > 0.0L ? t : 0.0L; };
    return {f(x.value), bounded_detail::monotoneError(f, x.value, x.error), x.unstable};
  }
  static B clampUnit(const B& x) {
    auto f = [](long double t) { return t > 0.0L ? (t < 1.0L ? t : 1.0L) : 0.0L; };
    return {f(x.value), bounded_detail::monotoneError(f, x.value, x.error), x.unstable};
  }
  // x > 0 ? a : 0. Where the float x may fall on the other side of 0, the result may be off by
  // the whole of a: a jump, flagged unstable.
  static B ifPositive(const B& x, const B& a) {
    if (x.value - x.error > 0.0L) return a;
    if (x.value + x.error <= 0.0L) return {0.0L, 0.0L, x.unstable};
    return {x.value > 0.0L ? a.value : 0.0L, bounded_detail::absl(a.value) + a.error, true};
  }
  // x ≥ c ? a : 0, likewise.
  static B ifAtLeast(const B& x, const B& c, const B& a) {
    const long double d = x.value - c.value;
    const long double slack = x.error + c.error;
    if (d >= slack) return {a.value, a.error, a.unstable || x.unstable || c.unstable};
    if (d < -slack) return {0.0L, 0.0L, x.unstable || c.unstable};
    return {d >= 0.0L ? a.value : 0.0L, bounded_detail::absl(a.value) + a.error, true};
  }
};

// The setup the bound runs on: each value is the truth's, each error |float − truth| (nonzero
// only where GL's float constants differ from the exact ones, e.g. cos(cutoff)). The two setups
// must describe the same scene (same key, same number of lights).
template <class M = FloatRounding>
LightingSetup<Bounded<M>> boundedSetup(const LightingSetup<float>& approx,
                                       const LightingSetup<long double>& truth);

// The float result's bound at one point: .value ≈ the long double result (bit-identical to
// shade<long double>), .error ≥ |shade<float> − value| per channel, .unstable where a
// discontinuity lies within the error.
template <class M = FloatRounding>
LitColor<Bounded<M>> errorBound(const LightingSetup<Bounded<M>>& setup, const glm::vec4& eyePos,
                                const glm::vec3& eyeNormal, bool backFace);

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace lighting_detail {

// spot_i (§2.14.1, p. 63): (P_pliV ⊙ ŝ_dli)^s_rli inside the cone (P_pliV ⊙ ŝ_dli ≥ cos c_rli),
// 0 outside. Mesa (calculate_light_attenuation): DP3(−VP, ŝ), SLT(cos, ·), ABS, POW, MUL; the
// spec's ≥ is kept here where Mesa tests > (they differ only exactly on the cone's edge).
template <class T>
T spotFactor(const V3<T>& vp, const CompiledLight<T>& light) {
  using Ops = ScalarOps<T>;
  const T d = dotGpu(neg(vp), light.spotDirection);
  return Ops::ifAtLeast(d, light.cosCutoff, Ops::pow(Ops::maxZero(d), light.spotExponent));
}

// att_i = 1/(k0 + k1·d + k2·d²) (eq. 2.4, p. 62). Mesa's program is RCP d ← RSQ, MUL (r·d,
// d, d·d), DP3 with k, RCP; NIR then folds rcp(rsq(x)) into sqrt(x) and sqrt(x)·sqrt(x) into x,
// so llvmpipe computes d = sqrt(VP·VP), d² = VP·VP, r·d = rsq·d (≈ 1, not exactly), summed
// ((k2·d² + k1·d) + k0·rd). Measured bit-exact against llvmpipe 22.3.6 (docs/lighting.md);
// shared/LLVMPIPE.md's d = 1/rsq, d² = d·d is the program before NIR and misses 1 in 5.
template <class T>
T distanceAttenuation(const V3<T>& k, T distanceSquared, T rsq) {
  const T d = ScalarOps<T>::sqrt(distanceSquared);
  const T rd = rsq * d;
  return T(1) / ((k.z * distanceSquared + k.y * d) + k.x * rd);
}

}  // namespace lighting_detail

template <class T>
Lighting<T>::Lighting(const LightingSetup<T>& setup) : key_(setup.key) {
  using namespace lighting_detail;
  using Ops = ScalarOps<T>;
  if (setup.lights.size() > scene::kMaxLights)
    throw std::invalid_argument("lighting: more than 8 lights");
  count_ = setup.lights.size();
  std::array<scene::LightKey, scene::kMaxLights> keys{};
  std::size_t enabled = 0;
  for (const scene::LightKey& k : setup.key.lights)
    if (k.enabled) keys[enabled++] = k;
  if (enabled != count_)
    throw std::invalid_argument("lighting: the key enables " + std::to_string(enabled) +
                                " lights, the setup has " + std::to_string(count_));

  for (int s = 0; s < 2; ++s) {
    const MaterialT<T>& m = s == 0 ? setup.front : setup.back;
    CompiledSide<T>& side = sides_[static_cast<std::size_t>(s)];
    side.emission = rgb(m.emission);                                   // e_cm
    side.sceneAmbient = mul(rgb(setup.sceneAmbient), rgb(m.ambient));  // a_cm·a_cs
    side.sceneColor =
        V3(side.sceneAmbient.x + side.emission.x, side.sceneAmbient.y + side.emission.y,
           side.sceneAmbient.z + side.emission.z);
    side.alpha = Ops::clampUnit(m.diffuse.w);  // A = alpha of d_cm (§2.14.1, p. 63)
    side.shininess = m.shininess;
  }

  const bool specular = key_.specular;
  const bool localViewer = key_.localViewer && specular;  // the viewer only moves ĥ
  for (std::size_t i = 0; i < count_; ++i) {
    const LightEye<T>& l = setup.lights[i];
    CompiledLight<T>& c = lights_[i];
    c.kind = lightKind(keys[i]);
    c.valueKind = lightKind(lightKeyOf(l));
    if (c.kind != c.valueKind)
      throw std::invalid_argument("lighting: light " + std::to_string(i) +
                                  ": the key's kind disagrees with its values");
    const V3 p = rgb(l.position);
    if (l.position.w != T(0)) {
      const T wInv = T(1) / l.position.w;  // light.c: positional light, divide by w
      c.position = scale(p, wInv);
    } else {
      c.direction = normalizeCpu(p);  // VP_pli for w = 0: the unit vector towards P
      c.halfInfinite =
          normalizeCpu(V3(c.direction.x + T(0), c.direction.y + T(0), c.direction.z + T(1)));
    }
    c.spotDirection = normalizeCpu(l.spotDirection);
    c.cosCutoff = l.spotCosCutoff;
    c.spotExponent = l.spotExponent;
    c.k = l.attenuation;
    if (c.kind == LightKind::DirectionalSpot) c.directionalSpot = spotFactor(c.direction, c);
    for (int s = 0; s < 2; ++s) {
      const MaterialT<T>& m = s == 0 ? setup.front : setup.back;
      auto& prod = c.side[static_cast<std::size_t>(s)];
      prod.ambient = mul(rgb(l.ambient), rgb(m.ambient));  // STATE_LIGHTPROD: light × material
      prod.diffuse = mul(rgb(l.diffuse), rgb(m.diffuse));
      prod.specular = mul(rgb(l.specular), rgb(m.specular));
      const bool used = s == 0 || key_.twoSide;
      const bool nonZero =
          prod.specular.x != T(0) || prod.specular.y != T(0) || prod.specular.z != T(0);
      if (used && nonZero && !specular)
        throw std::invalid_argument("lighting: key.specular is false but light " +
                                    std::to_string(i) + " has a specular product");
      c.hasSpecular[static_cast<std::size_t>(s)] = nonZero;
    }
    kernels_[i] = pick(c.kind, localViewer, specular);
  }
}

// One light's contribution, compiled for its kind and the global switches (§2.14.1, p. 63):
//   c += att_i·spot_i·[a_cm·a_cli + (n ⊙ VP_pli)·d_cm·d_cli + f_i·(n ⊙ ĥ_i)^s_rm·s_cm·s_cli]
// with the specular part going to `specular` (col0 itself, or the secondary colour).
template <class T>
template <LightKind K, bool LocalViewer, bool Specular>
void Lighting<T>::kernel(const CompiledLight<T>& light, const CompiledSide<T>& side,
                         const Vertex& v, V3& col0, V3& specular) {
  using namespace lighting_detail;
  using Ops = ScalarOps<T>;
  constexpr bool kPositional = isPositional(K);
  constexpr bool kSpot = isSpot(K);
  constexpr bool kAttenuated = isAttenuated(K);
  constexpr bool kFactor = kSpot || kAttenuated;  // Mesa: `att` defined
  const auto& prod = light.side[static_cast<std::size_t>(v.side)];

  V3 vp;                // VP_pli, unit
  T distanceSquared{};  // ||VP_pli||²
  T rsq{};              // 1/||VP_pli||
  if constexpr (kPositional) {
    const V3 d = sub(light.position, v.position);  // VP = P − V
    distanceSquared = dotGpu(d, d);
    rsq = rsqrt(distanceSquared);
    vp = scale(d, rsq);
  } else {
    vp = light.direction;
  }

  T att{};  // att_i·spot_i
  if constexpr (kFactor) {
    T spot{};
    if constexpr (kSpot) {
      if constexpr (kPositional)
        spot = spotFactor(vp, light);
      else
        spot = light.directionalSpot;  // spot_i applies to directional lights too (p. 63)
    }
    if constexpr (kAttenuated) {
      // att_i = 1/(k0 + k1·d + k2·d²) (eq. 2.4, p. 62), as llvmpipe evaluates it (measured,
      // bit-exact): d = sqrt(VP·VP), d² = VP·VP, k0 times rsq·d, ((k2·d² + k1·d) + k0·rd).
      const T distance = distanceAttenuation(light.k, distanceSquared, rsq);
      if constexpr (kSpot)
        att = distance * spot;
      else
        att = distance;
    } else {
      att = spot;
    }
  }

  const T nDotVP = dotGpu(v.normal, vp);
  T diffuse = Ops::maxZero(nDotVP);  // n ⊙ VP_pli
  if constexpr (kFactor) {
    diffuse = diffuse * att;
    mad(col0, att, prod.ambient);  // att·a_cm·a_cli
  } else {
    add(col0, prod.ambient);  // a_cm·a_cli
  }
  mad(col0, diffuse, prod.diffuse);  // (n ⊙ VP)·d_cm·d_cli

  if constexpr (Specular) {
    V3 h;  // ĥ_i (p. 63)
    if constexpr (LocalViewer)
      h = normalizeGpu(sub(vp, v.eyeHat));  // VP + VP_e, VP_e = −normalize(V)
    else if constexpr (kPositional)
      h = normalizeGpu(V3(vp.x + T(0), vp.y + T(0), vp.z + T(1)));  // VP + (0, 0, 1)
    else
      h = light.halfInfinite;  // CPU constant (STATE_LIGHT_HALF_VECTOR)
    // f_i·(n ⊙ ĥ)^s: f_i = 1 where n·VP > 0 (Mesa's LIT: x ≤ 0 gives 0).
    T power = Ops::ifPositive(nDotVP, Ops::pow(Ops::maxZero(dotGpu(v.normal, h)), side.shininess));
    if constexpr (kFactor) power = power * att;
    mad(specular, power, prod.specular);  // s_cm·s_cli
  }
}

template <class T>
typename Lighting<T>::Kernel Lighting<T>::pick(LightKind kind, bool localViewer, bool specular) {
  auto flags = [&]<LightKind K>() -> Kernel {
    if (!specular) return &kernel<K, false, false>;
    return localViewer ? &kernel<K, true, true> : &kernel<K, false, true>;
  };
  switch (kind) {
    case LightKind::Directional:
      return flags.template operator()<LightKind::Directional>();
    case LightKind::DirectionalSpot:
      return flags.template operator()<LightKind::DirectionalSpot>();
    case LightKind::Positional:
      return flags.template operator()<LightKind::Positional>();
    case LightKind::PositionalAttenuated:
      return flags.template operator()<LightKind::PositionalAttenuated>();
    case LightKind::PositionalSpot:
      return flags.template operator()<LightKind::PositionalSpot>();
    case LightKind::PositionalSpotAttenuated:
      return flags.template operator()<LightKind::PositionalSpotAttenuated>();
  }
  return &kernel<LightKind::Directional, false, false>;
}

template <class T>
typename Lighting<T>::Vertex Lighting<T>::vertex(const glm::vec<4, T>& eyePos,
                                                 const glm::vec<3, T>& eyeNormal, bool backFace,
                                                 bool needEyeHat) const {
  using namespace lighting_detail;
  Vertex v;
  v.side = key_.twoSide && backFace ? 1 : 0;  // two-sided: back material and −n (p. 64)
  V3 p(eyePos.x, eyePos.y, eyePos.z);
  // V as a point (the spec's vectors join points); Mesa uses xyz as is, the same for w = 1.
  if (eyePos.w != T(1)) p = scale(p, T(1) / eyePos.w);
  v.position = p;
  v.normal = v.side == 1 ? neg(eyeNormal) : eyeNormal;
  if (needEyeHat) v.eyeHat = normalizeGpu(p);
  return v;
}

template <class T>
LitColor<T> Lighting<T>::finish(const V3& col0, const V3& col1, int side) const {
  using Ops = ScalarOps<T>;
  // Clamped to [0, 1] (§2.14.6); c_sec = (0, 0, 0, 1) unless separate specular (p. 63).
  LitColor<T> r;
  r.primary = glm::vec<4, T>(Ops::clampUnit(col0.x), Ops::clampUnit(col0.y), Ops::clampUnit(col0.z),
                             sides_[static_cast<std::size_t>(side)].alpha);
  if (key_.separateSpecular)
    r.secondary = glm::vec<4, T>(Ops::clampUnit(col1.x), Ops::clampUnit(col1.y),
                                 Ops::clampUnit(col1.z), T(1));
  else
    r.secondary = glm::vec<4, T>(T(0), T(0), T(0), T(1));
  return r;
}

template <class T>
LitColor<T> Lighting<T>::shade(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                               bool backFace) const {
  // c_pri = e_cm + a_cm·a_cs + Σ_i (...) (eq. 2.1, p. 62), c_sec per color control.
  const Vertex v = vertex(eyePos, eyeNormal, backFace, key_.localViewer && key_.specular);
  const CompiledSide<T>& side = sides_[static_cast<std::size_t>(v.side)];
  V3 col0 = side.sceneColor;
  V3 col1(T(0));
  V3& specular = key_.separateSpecular ? col1 : col0;
  for (std::size_t i = 0; i < count_; ++i) kernels_[i](lights_[i], side, v, col0, specular);
  return finish(col0, col1, v.side);
}

template <class T>
template <bool Record>
LitColor<T> Lighting<T>::generic(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                                 bool backFace, Terms<T>* terms) const {
  using namespace lighting_detail;
  using Ops = ScalarOps<T>;
  const Vertex v = vertex(eyePos, eyeNormal, backFace, key_.localViewer);
  const CompiledSide<T>& side = sides_[static_cast<std::size_t>(v.side)];
  V3 col0 = side.sceneColor;
  V3 col1(T(0));
  V3& specularSum = key_.separateSpecular ? col1 : col0;
  auto rgb0 = [](const V3& c) { return glm::vec<4, T>(c.x, c.y, c.z, T(0)); };
  if constexpr (Record) {
    terms->emission = rgb0(side.emission);
    terms->sceneAmbient = rgb0(side.sceneAmbient);
    terms->lights.clear();
  }
  for (std::size_t i = 0; i < count_; ++i) {
    const CompiledLight<T>& light = lights_[i];
    const LightKind kind = light.valueKind;  // decided from the values, not the key
    const auto& prod = light.side[static_cast<std::size_t>(v.side)];
    V3 vp = light.direction;
    T distanceSquared(T(1));
    T rsq(T(1));
    if (isPositional(kind)) {
      const V3 d = sub(light.position, v.position);
      distanceSquared = dotGpu(d, d);
      rsq = rsqrt(distanceSquared);
      vp = scale(d, rsq);
    }
    // Every factor; 1 where the light has none (multiplying by an exact 1 changes no bit).
    T spot(T(1));
    if (isSpot(kind)) spot = isPositional(kind) ? spotFactor(vp, light) : light.directionalSpot;
    T distance(T(1));
    if (isAttenuated(kind)) distance = distanceAttenuation(light.k, distanceSquared, rsq);
    const T att = isAttenuated(kind) ? (isSpot(kind) ? distance * spot : distance) : spot;
    const T nDotVP = dotGpu(v.normal, vp);
    const T diffuse = Ops::maxZero(nDotVP) * att;
    V3 h;
    if (key_.localViewer)
      h = normalizeGpu(sub(vp, v.eyeHat));
    else if (isPositional(kind))
      h = normalizeGpu(V3(vp.x + T(0), vp.y + T(0), vp.z + T(1)));
    else
      h = light.halfInfinite;
    const T nDotH = dotGpu(v.normal, h);
    const T specularPower = Ops::ifPositive(nDotVP, Ops::pow(Ops::maxZero(nDotH), side.shininess));
    const T power = specularPower * att;
    mad(col0, att, prod.ambient);
    mad(col0, diffuse, prod.diffuse);
    // A zero product adds an exact zero; skipping it keeps inf·0 (an overflowing power) out.
    if (light.hasSpecular[static_cast<std::size_t>(v.side)]) mad(specularSum, power, prod.specular);
    if constexpr (Record) {
      LightTerms<T> t;
      t.attenuation = distance;
      t.spot = spot;
      t.nDotL = nDotVP;
      t.nDotH = nDotH;
      t.specularPower = specularPower;
      t.ambient = rgb0(scale(prod.ambient, att));
      t.diffuse = rgb0(scale(prod.diffuse, diffuse));
      t.specular = rgb0(scale(prod.specular, power));
      terms->lights.push_back(t);
    }
  }
  return finish(col0, col1, v.side);
}

template <class T>
LitColor<T> Lighting<T>::shadeGeneric(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                                      bool backFace) const {
  return generic<false>(eyePos, eyeNormal, backFace, nullptr);
}

template <class T>
Terms<T> Lighting<T>::terms(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                            bool backFace) const {
  Terms<T> t;
  t.result = generic<true>(eyePos, eyeNormal, backFace, &t);
  return t;
}

template <class M>
LightingSetup<Bounded<M>> boundedSetup(const LightingSetup<float>& approx,
                                       const LightingSetup<long double>& truth) {
  using B = Bounded<M>;
  if (approx.lights.size() != truth.lights.size() || !(approx.key == truth.key))
    throw std::invalid_argument("boundedSetup: the float and long double setups differ");
  auto s = [](float a, long double t) {
    return B(t, bounded_detail::absl(static_cast<long double>(a) - t));
  };
  auto v3 = [&](const glm::vec3& a, const glm::vec<3, long double>& t) {
    return glm::vec<3, B>(s(a.x, t.x), s(a.y, t.y), s(a.z, t.z));
  };
  auto v4 = [&](const glm::vec4& a, const glm::vec<4, long double>& t) {
    return glm::vec<4, B>(s(a.x, t.x), s(a.y, t.y), s(a.z, t.z), s(a.w, t.w));
  };
  auto material = [&](const MaterialT<float>& a, const MaterialT<long double>& t) {
    MaterialT<B> m;
    m.ambient = v4(a.ambient, t.ambient);
    m.diffuse = v4(a.diffuse, t.diffuse);
    m.specular = v4(a.specular, t.specular);
    m.emission = v4(a.emission, t.emission);
    m.shininess = s(a.shininess, t.shininess);
    return m;
  };
  LightingSetup<B> b;
  b.key = truth.key;
  for (std::size_t i = 0; i < truth.lights.size(); ++i) {
    const LightEye<float>& a = approx.lights[i];
    const LightEye<long double>& t = truth.lights[i];
    LightEye<B> l;
    l.position = v4(a.position, t.position);
    l.spotDirection = v3(a.spotDirection, t.spotDirection);
    l.ambient = v4(a.ambient, t.ambient);
    l.diffuse = v4(a.diffuse, t.diffuse);
    l.specular = v4(a.specular, t.specular);
    l.spotExponent = s(a.spotExponent, t.spotExponent);
    l.spotCutoff = s(a.spotCutoff, t.spotCutoff);
    l.spotCosCutoff = s(a.spotCosCutoff, t.spotCosCutoff);
    l.attenuation = v3(a.attenuation, t.attenuation);
    b.lights.push_back(l);
  }
  b.front = material(approx.front, truth.front);
  b.back = material(approx.back, truth.back);
  b.sceneAmbient = v4(approx.sceneAmbient, truth.sceneAmbient);
  return b;
}

template <class M>
LitColor<Bounded<M>> errorBound(const LightingSetup<Bounded<M>>& setup, const glm::vec4& eyePos,
                                const glm::vec3& eyeNormal, bool backFace) {
  using B = Bounded<M>;
  const glm::vec<4, B> p(B(eyePos.x), B(eyePos.y), B(eyePos.z), B(eyePos.w));
  const glm::vec<3, B> n(B(eyeNormal.x), B(eyeNormal.y), B(eyeNormal.z));
  return Lighting<B>(setup).shade(p, n, backFace);
}

extern template class Lighting<float>;
extern template class Lighting<double>;
extern template class Lighting<long double>;
extern template class Lighting<Bounded<FloatRounding>>;

}  // namespace lightlab::reference
