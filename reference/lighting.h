// The lighting equation of the OpenGL 2.1 specification, §2.14.1 (pp. 62–64), complete, for
// any scalar T (float, double, long double; a new type specializes ScalarOps below): the
// equation itself is equation.h's, written once; this file compiles its constants for one
// object (Lighting<T>) and instantiates it on GlmOps<T> (ScalarOps<T> and glm's 3-vectors).
//
// The float path mirrors Mesa 22.3's fixed-function vertex program (ffvertex_prog.c and the
// CPU-side constants of light.c / prog_statevars.c; docs/llvmpipe.md): normalize as dot,
// 1/sqrt, multiply; three-term dots summed ((z·z' + y·y') + x·x'); products of light and
// material colours formed first (STATE_LIGHTPROD); VP = P − V normalized by 1/sqrt;
// attenuation 1 / (k · (r·d, d, d²)) with d = sqrt(VP·VP), d² = VP·VP and r·d = (1/d)·d ≈ 1
// (measured, see equation.h's distanceAttenuation); per light ambient, then diffuse,
// then specular; multiply and add never fused (the build uses -ffp-contract=off). The same
// code in long double is the truth the float path and GL are judged against.
//
// Specialized on the LightingKey: each light runs a kernel compiled for its kind (directional
// or positional, spot, attenuated) and the global switches (local viewer, specular present),
// chosen once when a Lighting<T> is built (pick); terms the key rules out are not computed.
// shadeGeneric evaluates every term and decides at run time from the light values; in float it
// is bit-identical to the specialized path (tests/unit/reference_random_test.cpp).
//
// Bound<Exact, Model> (reference/bound.h) runs the same code as a running error analysis: the
// exact value and a bound on how far an arithmetic model can be from it.
#pragma once

#include "reference/equation.h"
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

// DP3 as llvmpipe sums it: ((z·z' + y·y') + x·x') (docs/llvmpipe.md; measured bit-exact).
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
template <class T>
V3<T> mul(const V3<T>& a, const V3<T>& b) {
  return V3<T>(a.x * b.x, a.y * b.y, a.z * b.z);
}
template <class T>
V3<T> rgb(const glm::vec<4, T>& c) {
  return V3<T>(c.x, c.y, c.z);
}

}  // namespace lighting_detail

// The light's kind from its key (the kinds: equation.h).
constexpr LightKind lightKind(const scene::LightKey& k) {
  if (!k.positional) return k.spot ? LightKind::DirectionalSpot : LightKind::Directional;
  if (k.spot) return k.attenuated ? LightKind::PositionalSpotAttenuated : LightKind::PositionalSpot;
  return k.attenuated ? LightKind::PositionalAttenuated : LightKind::Positional;
}

// The equation's arithmetic (equation.h) on one point in T: ScalarOps<T> and glm's 3-vectors.
template <class T>
struct GlmOps {
  using S = T;
  using V = lighting_detail::V3<T>;
  static T one() { return T(1); }
  static T zero() { return T(0); }
  static const V& vec(const V& v) { return v; }
  static const T& scalar(const T& s) { return s; }
  static T dot(const V& a, const V& b) { return lighting_detail::dotGpu(a, b); }
  static V sub(const V& a, const V& b) { return lighting_detail::sub(a, b); }
  static V neg(const V& a) { return lighting_detail::neg(a); }
  static V scale(const V& v, const T& s) { return lighting_detail::scale(v, s); }
  static V plusZ(const V& v) { return V(v.x + T(0), v.y + T(0), v.z + T(1)); }  // VP + (0, 0, 1)
  static T sqrt(const T& x) { return ScalarOps<T>::sqrt(x); }
  static T rsqrt(const T& x) { return lighting_detail::rsqrt(x); }
  static V normalize(const V& v) { return lighting_detail::normalizeGpu(v); }
  static V dehomogenize(const V& p, const T& w) {
    return w != T(1) ? lighting_detail::scale(p, T(1) / w) : p;
  }
  static void mad(V& c, const T& f, const V& p) {  // MAD as a separate multiply and add
    c.x = f * p.x + c.x;
    c.y = f * p.y + c.y;
    c.z = f * p.z + c.z;
  }
  static void add(V& c, const V& p) {  // ADD col0, ambient, col0
    c.x = p.x + c.x;
    c.y = p.y + c.y;
    c.z = p.z + c.z;
  }
  static T maxZero(const T& x) { return ScalarOps<T>::maxZero(x); }
  static T clampUnit(const T& x) { return ScalarOps<T>::clampUnit(x); }
  static T pow(const T& x, const T& y) { return ScalarOps<T>::pow(x, y); }
  static T ifPositive(const T& x, const T& a) { return ScalarOps<T>::ifPositive(x, a); }
  static T powIfPositive(const T& x, const T& base, const T& e) {
    return ScalarOps<T>::ifPositive(x, ScalarOps<T>::pow(base, e));
  }
  static T powIfAtLeast(const T& x, const T& c, const T& base, const T& e) {
    return ScalarOps<T>::ifAtLeast(x, c, ScalarOps<T>::pow(base, e));
  }
};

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
  // The kernels follow setup.key (Scene::key's, for a scene); shadeGeneric decides each light's
  // kind from its values. Throws std::invalid_argument when the key enables another number of
  // lights than setup.lights holds, or more than 8.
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
  // The colours of the sums on `side` (0 front, 1 back): clamped, alpha, secondary.
  LitColor<T> color(const equation::Sums<GlmOps<T>>& sums, int side) const;

 private:
  using V3 = lighting_detail::V3<T>;
  using Point = equation::Point<GlmOps<T>>;
  // One light's term (equation.h), compiled for its kind and the key's switches.
  using Kernel = void (*)(const CompiledLight<T>&, const CompiledSide<T>&, int side, const Point&,
                          V3& col0, V3& specular);
  template <LightKind K, bool LocalViewer, bool Specular>
  static void kernel(const CompiledLight<T>& light, const CompiledSide<T>& side, int s,
                     const Point& v, V3& col0, V3& specular);
  static Kernel pick(LightKind kind, bool localViewer, bool specular);
  template <bool Record>
  LIGHTLAB_EQUATION_INLINE LitColor<T> generic(const glm::vec<4, T>& eyePos,
                                               const glm::vec<3, T>& eyeNormal, bool backFace,
                                               Terms<T>* terms) const;
  int sideOf(bool backFace) const { return key_.twoSide && backFace ? 1 : 0; }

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
// Implementation.

namespace lighting_detail {

// spot_i at VP (equation.h), for the constant of a directional spot light.
template <class T>
T spotFactor(const V3<T>& vp, const CompiledLight<T>& light) {
  return equation::spotFactor(GlmOps<T>{}, vp, light);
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
    // The generic path decides from the values (valueKind), the kernels from the key (kind).
    if (c.kind == LightKind::DirectionalSpot || c.valueKind == LightKind::DirectionalSpot)
      c.directionalSpot = spotFactor(c.direction, c);
    for (int s = 0; s < 2; ++s) {
      const MaterialT<T>& m = s == 0 ? setup.front : setup.back;
      auto& prod = c.side[static_cast<std::size_t>(s)];
      prod.ambient = mul(rgb(l.ambient), rgb(m.ambient));  // STATE_LIGHTPROD: light × material
      prod.diffuse = mul(rgb(l.diffuse), rgb(m.diffuse));
      prod.specular = mul(rgb(l.specular), rgb(m.specular));
      const bool nonZero =
          prod.specular.x != T(0) || prod.specular.y != T(0) || prod.specular.z != T(0);
      c.hasSpecular[static_cast<std::size_t>(s)] = nonZero;
    }
    kernels_[i] = pick(c.kind, localViewer, specular);
  }
}

// One light's term (equation.h) for the key's kind and switches: what they rule out is not
// compiled.
template <class T>
template <LightKind K, bool LocalViewer, bool Specular>
void Lighting<T>::kernel(const CompiledLight<T>& light, const CompiledSide<T>& side, int s,
                         const Point& v, V3& col0, V3& specular) {
  equation::lightTerm(GlmOps<T>{}, equation::FixedKind<K>{},
                      equation::FixedSwitches<LocalViewer, Specular>{}, equation::GlLaws{}, light,
                      s, v, side.shininess, col0, specular);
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
LitColor<T> Lighting<T>::color(const equation::Sums<GlmOps<T>>& sums, int side) const {
  const GlmOps<T> ops;
  // Clamped to [0, 1] (§2.14.6); c_sec = (0, 0, 0, 1) unless separate specular (p. 63).
  const V3 primary = equation::clamp(ops, sums.col0);
  LitColor<T> r;
  r.primary = glm::vec<4, T>(primary, sides_[static_cast<std::size_t>(side)].alpha);
  if (key_.separateSpecular)
    r.secondary = glm::vec<4, T>(equation::clamp(ops, sums.col1), T(1));
  else
    r.secondary = glm::vec<4, T>(T(0), T(0), T(0), T(1));
  return r;
}

template <class T>
LitColor<T> Lighting<T>::shade(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                               bool backFace) const {
  const GlmOps<T> ops;
  const int s = sideOf(backFace);
  const Point v = equation::point(ops, V3(eyePos), eyePos.w, eyeNormal, s == 1,
                                  key_.localViewer && key_.specular);
  const CompiledSide<T>& side = sides_[static_cast<std::size_t>(s)];
  return color(equation::sum(
                   ops, side.sceneColor, key_.separateSpecular, static_cast<int>(count_),
                   [&](int i, V3& col0, V3& specular) __attribute__((always_inline)) {
                     const auto l = static_cast<std::size_t>(i);
                     kernels_[l](lights_[l], side, s, v, col0, specular);
                   }),
               s);
}

// Every term, the light's kind from its values (CompiledLight::valueKind); with Record, each
// light's terms into *terms.
template <class T>
template <bool Record>
LitColor<T> Lighting<T>::generic(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                                 bool backFace, Terms<T>* terms) const {
  using namespace lighting_detail;
  const GlmOps<T> ops;
  const int s = sideOf(backFace);
  const Point v = equation::point(ops, V3(eyePos), eyePos.w, eyeNormal, s == 1, key_.localViewer);
  const CompiledSide<T>& side = sides_[static_cast<std::size_t>(s)];
  auto rgb0 = [](const V3& c) { return glm::vec<4, T>(c.x, c.y, c.z, T(0)); };
  if constexpr (Record) {
    terms->emission = rgb0(side.emission);
    terms->sceneAmbient = rgb0(side.sceneAmbient);
    terms->lights.clear();
  }
  equation::ValueSwitches switches;
  switches.localViewer = key_.localViewer;
  const auto sums = equation::sum(
      ops, side.sceneColor, key_.separateSpecular,
      static_cast<int>(count_), [&](int i, V3& col0, V3& specular) __attribute__((always_inline)) {
        const CompiledLight<T>& light = lights_[static_cast<std::size_t>(i)];
        const auto& prod = light.side[static_cast<std::size_t>(s)];
        auto record = [&](const equation::TermValues<T>& t) {
          if constexpr (Record) {
            LightTerms<T> r;
            r.attenuation = t.distance;
            r.spot = t.spot;
            r.nDotL = t.nDotVP;
            r.nDotH = t.specular.nDotH;
            r.specularPower = t.specular.power;
            r.ambient = rgb0(scale(prod.ambient, t.att));
            r.diffuse = rgb0(scale(prod.diffuse, t.diffuse));
            r.specular = rgb0(scale(prod.specular, t.power));
            terms->lights.push_back(r);
          }
        };
        equation::lightTerm(ops, equation::valueKind(light.valueKind), switches, equation::GlLaws{},
                            light, s, v, side.shininess, col0, specular, record);
      });
  return color(sums, s);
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

extern template class Lighting<float>;
extern template class Lighting<double>;
extern template class Lighting<long double>;

}  // namespace lightlab::reference
