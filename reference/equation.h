// The lighting equation of the OpenGL 2.1 specification, §2.14.1 (pp. 62–64), written once: the
// point a vertex is lit at, one light's term, the sum over the lights and the clamp. Every path
// of the reference instantiates it (docs/lighting.md, "One equation"):
//   Lighting<T>::kernel   the light's kind and the key's switches fixed at compile time
//                         (FixedKind, FixedSwitches), chosen once when a Lighting<T> is built;
//   Lighting<T>::generic  the kind decided from the light's values at run time (ValueKind),
//                         every term evaluated and, for `inspect`, recorded;
//   ModelLighting<T>      the lecture's models (models.h): other laws for the specular term, the
//                         distance factor and the spot factor in place of GL's (GlLaws);
//   the fast path         fast_kernels.inl's lightKernel, 8 lanes at a time.
//
// The arithmetic is an `ops` object: its scalar S and 3-vector V (members .x .y .z), S's + − × ÷
// and comparisons, and
//   one() zero()              1 and 0
//   vec(c) scalar(c)          a light's or material's constant as a V or an S
//   dot sub neg scale plusZ   dotGpu ((z·z' + y·y') + x·x'), a − b, −a, a·s, a + (0, 0, 1)
//   sqrt rsqrt normalize      IEEE sqrt, 1/sqrt (two roundings), v·rsqrt(v·v) (DP3, RSQ, MUL)
//   dehomogenize(p, w)        p/w where w ≠ 1 (p·(1/w)), p itself where w = 1
//   mad(c, f, p) add(c, p)    c = f·p + c and c = p + c per channel, never fused (p: a
//                             light × material product, as the light holds it)
//   maxZero clampUnit         x ⊙ 0 = max(x, 0) and the [0, 1] clamp (−0 and NaN give +0)
//   powIfPositive(x, b, e)    x > 0 ? b^e : 0 (the f_i switch on (n ⊙ ĥ)^s; 0⁰ = 1)
//   powIfAtLeast(x, c, b, e)  x ≥ c ? b^e : 0 (the spot cone on (−VP ⊙ ŝ)^e)
// GlmOps<T> (lighting.h) is the scalar one, for every T that specializes ScalarOps<T> (float,
// double, long double, __float128 and Bound<Exact, Model>, bound.h); F8Ops (fast_kernels.inl)
// computes 8 lanes at once, the two selections as lane masks and pow only in the lanes they keep.
//
// Every operation is Mesa's, in Mesa's order (docs/lighting.md, "The float path"), and the build
// never fuses a multiply and an add (-ffp-contract=off): the order written here is the order of
// the roundings. A factor the light lacks (spot, distance) is not multiplied by.
//
// fast_kernels_avx2.cpp includes this file first under `#pragma GCC target("avx2,fma")`: it
// includes nothing but <cstdint>; the kinds' functions are constexpr (the fast kernels use them
// in constant expressions only), and every other function is always inlined and a template that
// each ISA build instantiates on its own F8Ops (internal linkage), so the linker merges nothing
// between the builds and the fast path's kernels keep their code.
#pragma once

#include <cstdint>

#define LIGHTLAB_EQUATION_INLINE inline __attribute__((always_inline))

namespace lightlab::reference {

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

namespace equation {

// --- The key ----------------------------------------------------------------------------------

// The light's kind known at compile time (the key's): `if (kind.spot)` is a constant, and the
// branches it rules out are not compiled.
template <LightKind K>
struct FixedKind {
  static constexpr bool positional = isPositional(K);
  static constexpr bool spot = isSpot(K);
  static constexpr bool attenuated = isAttenuated(K);
};
// The light's kind decided at run time, from its values (lightKeyOf).
struct ValueKind {
  bool positional = false, spot = false, attenuated = false;
};
constexpr ValueKind valueKind(LightKind k) { return {isPositional(k), isSpot(k), isAttenuated(k)}; }

// The key's global switches at compile time: the local viewer (which only moves ĥ) and whether
// any light has a specular product (without one there is no ĥ and no pow).
template <bool LocalViewer, bool Specular>
struct FixedSwitches {
  static constexpr bool localViewer = LocalViewer;
  template <class Light>
  static constexpr LIGHTLAB_EQUATION_INLINE bool computesSpecular(const Light&, int) {
    return Specular;
  }
  template <class Light>
  static constexpr LIGHTLAB_EQUATION_INLINE bool addsSpecular(const Light&, int) {
    return true;
  }
};
// At run time, as the generic path decides: the specular term is always evaluated (recorded),
// and added where the light's specular product on this side is non-zero (skipping a zero
// product keeps inf·0, an overflowing power, out of the sum).
struct ValueSwitches {
  bool localViewer = false;
  template <class Light>
  static bool computesSpecular(const Light&, int) {
    return true;
  }
  template <class Light>
  static bool addsSpecular(const Light& light, int side) {
    return light.hasSpecular[static_cast<unsigned>(side)];
  }
};

// --- The point --------------------------------------------------------------------------------

// Where a vertex is lit: V dehomogenized (the spec's vectors join points; Mesa uses xyz as is,
// the same for w = 1), n or −n for a two-sided back face (p. 64), normalize(V) for a local
// viewer.
template <class Ops>
struct Point {
  typename Ops::V position, normal, eyeHat;
};

template <class Ops, class P = Point<Ops>>
LIGHTLAB_EQUATION_INLINE P point(const Ops& ops, const typename Ops::V& position,
                                 const typename Ops::S& w, const typename Ops::V& normal,
                                 bool backFace, bool needEyeHat) {
  P p;
  p.position = ops.dehomogenize(position, w);
  p.normal = normal;
  if (backFace) p.normal = ops.neg(p.normal);
  if (needEyeHat) p.eyeHat = ops.normalize(p.position);  // emit_normalize_vec3
  return p;
}

// --- GL's laws --------------------------------------------------------------------------------

// A factor of the term, or none (the light has no spot, no attenuation): value is then 1 and is
// never multiplied by.
template <class S>
struct Factor {
  S value;
  bool present;
};

// What the specular law gives: n·ĥ (GL's law; raw), the term before the f_i switch (the
// lecture's laws), and f_i times the term.
template <class S>
struct Specular {
  S nDotH, term, power;
};

// spot_i (§2.14.1, p. 63): (P_pliV ⊙ ŝ_dli)^s_rli inside the cone (P_pliV ⊙ ŝ_dli ≥ cos c_rli),
// 0 outside. Mesa (calculate_light_attenuation): DP3(−VP, ŝ), SLT(cos, ·), ABS, POW, MUL; the
// spec's ≥ is kept here where Mesa tests > (they differ only exactly on the cone's edge).
template <class Ops, class Light>
LIGHTLAB_EQUATION_INLINE typename Ops::S spotFactor(const Ops& ops, const typename Ops::V& vp,
                                                    const Light& light) {
  const typename Ops::S d = ops.dot(ops.neg(vp), ops.vec(light.spotDirection));
  return ops.powIfAtLeast(d, ops.scalar(light.cosCutoff), ops.maxZero(d), light.spotExponent);
}

// att_i = 1/(k0 + k1·d + k2·d²) (eq. 2.4, p. 62). Mesa's program is RCP d ← RSQ, MUL (r·d,
// d, d·d), DP3 with k, RCP; NIR then folds rcp(rsq(x)) into sqrt(x) and sqrt(x)·sqrt(x) into x,
// so llvmpipe computes d = sqrt(VP·VP), d² = VP·VP, r·d = rsq·d (≈ 1, not exactly), summed
// ((k2·d² + k1·d) + k0·rd). Measured bit-exact against llvmpipe 22.3.6 (docs/lighting.md); the
// program before NIR (d = 1/rsq, d² = d·d) misses 1 in 5.
template <class Ops>
LIGHTLAB_EQUATION_INLINE typename Ops::S distanceAttenuation(const Ops& ops,
                                                             const typename Ops::V& k,
                                                             const typename Ops::S& distanceSquared,
                                                             const typename Ops::S& rsq) {
  const typename Ops::S d = ops.sqrt(distanceSquared);
  const typename Ops::S rd = rsq * d;
  return ops.one() / ((k.z * distanceSquared + k.y * d) + k.x * rd);
}

// n·ĥ_i (raw), ĥ_i (p. 63) = normalize(VP + VP_e) with VP_e = −normalize(V) for a local viewer,
// (0, 0, 1) for an infinite one; for a directional light and an infinite viewer the CPU constant
// (STATE_LIGHT_HALF_VECTOR). Each branch takes its own dot: no ĥ is copied out.
template <class Ops, class Kind, class Light, class P>
LIGHTLAB_EQUATION_INLINE typename Ops::S nDotHalf(const Ops& ops, const Kind& kind,
                                                  bool localViewer, const Light& light, const P& v,
                                                  const typename Ops::V& vp) {
  if (localViewer) return ops.dot(v.normal, ops.normalize(ops.sub(vp, v.eyeHat)));
  if (kind.positional) return ops.dot(v.normal, ops.normalize(ops.plusZ(vp)));
  return ops.dot(v.normal, ops.vec(light.halfInfinite));
}

// GL's laws (§2.14.1): the spot factor, eq. 2.4's distance factor and Blinn's (n ⊙ ĥ)^s. The
// lecture's laws (models.h) replace any of the three.
struct GlLaws {
  // spot_i for a spot light; it applies to directional lights too (p. 63), where it is the same
  // at every vertex (a constant of the light).
  template <class Ops, class Kind, class Light, class P>
  static LIGHTLAB_EQUATION_INLINE Factor<typename Ops::S> spot(const Ops& ops, const Kind& kind,
                                                               const Light& light, const P&,
                                                               const typename Ops::V& vp) {
    if (!kind.spot) return {ops.one(), false};
    if (kind.positional) return {spotFactor(ops, vp, light), true};
    return {ops.scalar(light.directionalSpot), true};
  }
  // att_i for an attenuated positional light.
  template <class Ops, class Kind, class Light, class P>
  static LIGHTLAB_EQUATION_INLINE Factor<typename Ops::S> distance(
      const Ops& ops, const Kind& kind, const Light& light, const P&,
      const typename Ops::S& distanceSquared, const typename Ops::S& rsq) {
    if (!kind.attenuated) return {ops.one(), false};
    return {distanceAttenuation(ops, ops.vec(light.k), distanceSquared, rsq), true};
  }
  // f_i·(n ⊙ ĥ)^s_rm: f_i = 1 where n·VP > 0 (Mesa's LIT: x ≤ 0 gives 0).
  template <class Ops, class Kind, class Light, class P, class Exponent>
  static LIGHTLAB_EQUATION_INLINE Specular<typename Ops::S> specular(
      const Ops& ops, const Kind& kind, bool localViewer, const Light& light, const P& v,
      const typename Ops::V& vp, const typename Ops::S& nDotVP, const Exponent& shininess) {
    const typename Ops::S nDotH = nDotHalf(ops, kind, localViewer, light, v, vp);
    return {nDotH, ops.zero(), ops.powIfPositive(nDotVP, ops.maxZero(nDotH), shininess)};
  }
};

// --- One light's term -------------------------------------------------------------------------

// Every value of one light's term at one point (unclamped), for a path that records them:
// distance and spot are 1 where the light has no such factor, att their product.
template <class S>
struct TermValues {
  S distance, spot, att;
  S nDotVP;   // n·VP (raw)
  S diffuse;  // (n ⊙ VP)·att
  Specular<S> specular;
  S power;  // f_i·term·att (0 where the specular term is not computed)
};

// Records nothing: the shading paths.
struct NoRecord {
  template <class S>
  LIGHTLAB_EQUATION_INLINE void operator()(const TermValues<S>&) const {}
};

// One light's contribution (§2.14.1, p. 63):
//   c += att_i·spot_i·[a_cm·a_cli + (n ⊙ VP_pli)·d_cm·d_cli + f_i·(n ⊙ ĥ_i)^s_rm·s_cm·s_cli]
// with the specular part going to `specularSum` (col0 itself, or the secondary colour). Light:
// the compiled constants (position = P/w, direction = normalize(P) for w = 0, halfInfinite,
// spotDirection = ŝ, k, cosCutoff, spotExponent, directionalSpot, and per side the products
// side[s].ambient = a_cli·a_cm, .diffuse, .specular formed first, as STATE_LIGHTPROD).
template <class Ops, class Kind, class Switches, class Laws, class Light, class P, class Exponent,
          class Record = NoRecord>
LIGHTLAB_EQUATION_INLINE void lightTerm(const Ops& ops, const Kind& kind, const Switches& switches,
                                        const Laws& laws, const Light& light, int side, const P& v,
                                        const Exponent& shininess, typename Ops::V& col0,
                                        typename Ops::V& specularSum, Record&& record = {}) {
  using S = typename Ops::S;
  using V = typename Ops::V;
  const auto& products = light.side[static_cast<unsigned>(side)];

  V vp;                           // VP_pli, unit
  S distanceSquared = ops.one();  // ||VP_pli||²
  S rsq = ops.one();              // 1/||VP_pli||
  if (kind.positional) {
    const V d = ops.sub(ops.vec(light.position), v.position);  // VP = P − V
    distanceSquared = ops.dot(d, d);
    rsq = ops.rsqrt(distanceSquared);
    vp = ops.scale(d, rsq);
  } else {
    vp = ops.vec(light.direction);
  }

  // att_i·spot_i (Mesa: `att`), where the light has either factor.
  const Factor<S> spot = laws.spot(ops, kind, light, v, vp);
  const Factor<S> distance = laws.distance(ops, kind, light, v, distanceSquared, rsq);
  Factor<S> att = spot;
  if (distance.present) att = {spot.present ? distance.value * spot.value : distance.value, true};

  const S nDotVP = ops.dot(v.normal, vp);
  S diffuse = ops.maxZero(nDotVP);  // n ⊙ VP_pli
  if (att.present) {
    diffuse = diffuse * att.value;
    ops.mad(col0, att.value, products.ambient);  // att·a_cm·a_cli
  } else {
    ops.add(col0, products.ambient);  // a_cm·a_cli
  }
  ops.mad(col0, diffuse, products.diffuse);  // (n ⊙ VP)·d_cm·d_cli

  Specular<S> specular{ops.zero(), ops.zero(), ops.zero()};
  S power = ops.zero();
  if (switches.computesSpecular(light, side)) {
    specular = laws.specular(ops, kind, switches.localViewer, light, v, vp, nDotVP, shininess);
    power = att.present ? specular.power * att.value : specular.power;
    if (switches.addsSpecular(light, side))
      ops.mad(specularSum, power, products.specular);  // s_cm·s_cli
  }
  record(TermValues<S>{distance.value, spot.value, att.value, nDotVP, diffuse, specular, power});
}

// --- The sum ----------------------------------------------------------------------------------

template <class Ops>
struct Sums {
  typename Ops::V col0, col1;  // primary, and secondary (separate specular)
};

// c_pri = e_cm + a_cm·a_cs + Σ_i (...) (eq. 2.1, p. 62), light by light in GL order; the
// specular parts go to c_sec with separate specular (p. 63). sceneColor: a_cs·a_cm + e_cm
// (STATE_LIGHTMODEL_SCENECOLOR); term(i, col0, specularSum) adds light i.
template <class Ops, class Term>
LIGHTLAB_EQUATION_INLINE Sums<Ops> sum(const Ops& ops, const typename Ops::V& sceneColor,
                                       bool separateSpecular, int count, Term&& term) {
  Sums<Ops> s;
  s.col0 = sceneColor;
  s.col1.x = ops.zero();  // channel by channel: GCC zeroed the whole 8-lane pair with rep stos
  s.col1.y = ops.zero();
  s.col1.z = ops.zero();
  typename Ops::V& specularSum = separateSpecular ? s.col1 : s.col0;
  for (int i = 0; i < count; ++i) term(i, s.col0, specularSum);
  return s;
}

// Each channel clamped to [0, 1] (§2.14.6, Clamping or Masking).
template <class Ops>
LIGHTLAB_EQUATION_INLINE typename Ops::V clamp(const Ops& ops, const typename Ops::V& c) {
  typename Ops::V r;
  r.x = ops.clampUnit(c.x);
  r.y = ops.clampUnit(c.y);
  r.z = ops.clampUnit(c.z);
  return r;
}

}  // namespace equation
}  // namespace lightlab::reference
