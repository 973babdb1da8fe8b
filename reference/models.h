// The lecture's illumination models beyond GL (chapter 7; docs/models.md), for any scalar T
// (float, double, long double), as a ShaderFactory for renderWith<T>:
//   specular  Blinn's (N·H)^n (GL's, §2.14.1), Phong's cos^n(R, V) (7.2), Torrance–Sparrow's
//             microfacet term with roughness, Fresnel and masking (7.4);
//   distance  GL's 1/(k0 + k1·d + k2·d²) (eq. 2.4), the lecture's 1/d², min(1/(c1 + c2·d +
//             c3·d²), 1) and 1/(d0 + d) with d0 the distance to the observer (7.2);
//   spot      GL's spot factor, and Warn's directed source cos^c γ (7.4), which is the same
//             factor: GL's spot exponent is Warn's concentration c.
// Everything else is GL's equation: equation.h's one term with these laws in place of GL's
// (LectureLaws), on Lighting<T>'s compiled constants, so that with GL's models (blinn, gl, gl or
// warn) ModelLighting gives lighting.h's result bit for bit
// (tests/unit/reference_models_test.cpp). Phong shading is the renderer's (shade = "phong": the
// interpolated normal, renormalized, lit per pixel).
#pragma once

#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/renderer.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace lightlab::reference {

namespace models {

template <class T>
using V3 = glm::vec<3, T>;

// --- Specular terms: what multiplies ks·Ip (s_cm·s_cli), before the f_i switch ----------------

// Blinn (GL, §2.14.1 p. 63): (N ⊙ Ĥ)^n, Ĥ the unit half vector between L and V; 0⁰ = 1.
template <class T>
T blinn(T nDotH, T shininess) {
  return ScalarOps<T>::pow(ScalarOps<T>::maxZero(nDotH), shininess);
}

// The lecture's mirror direction (7.2, "Réflexion spéculaire"): R = 2(N·L)N − L, the
// reflection of L about N (N unit).
template <class T>
V3<T> reflect(const V3<T>& n, const V3<T>& l) {
  const T twoNl = T(2) * lighting_detail::dotGpu(n, l);
  return V3<T>(twoNl * n.x - l.x, twoNl * n.y - l.y, twoNl * n.z - l.z);
}

// Phong (7.2): "le modèle spéculaire de Phong fait décroître l'intensité de cette réflexion
// selon cos^n α entre les vecteurs R et V": (max(R·V, 0))^n; 0⁰ = 1 as GL's.
template <class T>
T phong(T rDotV, T shininess) {
  return ScalarOps<T>::pow(ScalarOps<T>::maxZero(rDotV), shininess);
}

// Torrance–Sparrow (7.4, "prend en compte la rugosité réelle des surfaces"), in Cook and
// Torrance's form (1982): the surface is V-grooved microfacets with slopes distributed as
// Beckmann's, each a Fresnel mirror. Reflected radiance f·Ip·(N·L) with f = F·D·G/(4(N·L)(N·V))
// gives Ip·F·D·G/(4 N·V); divided by its value at normal incidence (N = L = V: F0·D(0)/4) so
// that ks is the peak, as in Blinn's and Phong's terms:
//   term = (F/F0)·(D/D(0))·G/(N·V).

// D(α)/D(0) = exp(−tan²α/m²)/cos⁴α, Beckmann's distribution D = exp(−tan²α/m²)/(π m² cos⁴α)
// of the facet normal Ĥ at angle α from N (cos α = N·Ĥ > 0), m the RMS slope (roughness).
template <class T>
T beckmannRatio(T nDotH, T roughness) {
  using std::exp;
  if (!(nDotH > T(0))) return T(0);
  const T c2 = nDotH * nDotH;
  const T tan2 = (T(1) - c2) / c2;
  return exp(-tan2 / (roughness * roughness)) / (c2 * c2);
}

// G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H)): the light the V-grooves leave after
// masking (toward V) and shadowing (from L) (Torrance–Sparrow 1967; Blinn 1977).
template <class T>
T masking(T nDotH, T nDotV, T nDotL, T vDotH) {
  if (!(vDotH > T(0))) return T(0);
  const T viewer = T(2) * nDotH * nDotV / vDotH;
  const T light = T(2) * nDotH * nDotL / vDotH;
  T g = T(1);
  if (viewer < g) g = viewer;
  if (light < g) g = light;
  return g;
}

// Fresnel's reflectance of unpolarized light on a dielectric of index η at incidence c = V·Ĥ
// (Cook–Torrance): g = √(η² + c² − 1), F = ½ ((g − c)/(g + c))² (1 + ((c(g + c) − 1)/(c(g − c) +
// 1))²); F(1) = F0 = ((η − 1)/(η + 1))².
template <class T>
T fresnel(T c, T eta) {
  const T g = ScalarOps<T>::sqrt(eta * eta + c * c - T(1));
  const T a = (g - c) / (g + c);
  const T b = (c * (g + c) - T(1)) / (c * (g - c) + T(1));
  return T(0.5) * a * a * (T(1) + b * b);
}
template <class T>
T fresnelNormal(T eta) {
  const T a = (eta - T(1)) / (eta + T(1));
  return a * a;
}

// The term above for unit n, l (toward the light), v (toward the eye); 0 where N·V ≤ 0 (the
// point faces away from the eye) or N·Ĥ ≤ 0. The f_i switch (N·L > 0) is the caller's.
template <class T>
T torranceSparrow(const V3<T>& n, const V3<T>& l, const V3<T>& v, T roughness, T eta) {
  using lighting_detail::dotGpu;
  const V3<T> h = lighting_detail::normalizeGpu(V3<T>(l.x + v.x, l.y + v.y, l.z + v.z));
  const T nDotH = dotGpu(n, h), nDotV = dotGpu(n, v), nDotL = dotGpu(n, l), vDotH = dotGpu(v, h);
  if (!(nDotV > T(0)) || !(nDotH > T(0))) return T(0);
  const T f = fresnel(vDotH, eta) / fresnelNormal(eta);
  return f * beckmannRatio(nDotH, roughness) * masking(nDotH, nDotV, nDotL, vDotH) / nDotV;
}

// --- Distance factors f_att (7.2, "Facteur d'atténuation"), d = ‖P − V‖ -----------------------

// "fatt = 1/d²: mauvais rendu avec ce modèle d'éclairage".
template <class T>
T inverseSquare(T distanceSquared) {
  return T(1) / distanceSquared;
}
// "fatt = min(1/(C1 + C2·d + C3·d²), 1): meilleure simulation de l'atténuation, Ci associés à
// la source" (c = the light's attenuation coefficients).
template <class T>
T clamped(const V3<T>& c, T distance, T distanceSquared) {
  const T f = T(1) / ((c.x + c.y * distance) + c.z * distanceSquared);
  return f < T(1) ? f : T(1);
}
// "fatt = 1/(d0 + d): prise en compte de la position de l'observateur, d0 distance de l'objet à
// l'observateur".
template <class T>
T observer(T observerDistance, T distance) {
  return T(1) / (observerDistance + distance);
}

// --- Warn's directed source (7.4) -----------------------------------------------------------

// Warn (1983): a point source with an axis ŝ whose intensity toward the point is Ip·cos^c γ,
// γ the angle between ŝ and the direction from the source to the point (−L), c the
// concentration; a cone (cutoff) limits it. GL's spot factor (§2.14.1 p. 63) is this formula:
// (−VP ⊙ ŝ)^e inside the cutoff, e = c. With a cone it is equation.h's spotFactor itself (the
// light's ŝ, e and cos(cutoff)); without one (cutoff 180, no spot in GL) the falloff alone,
// by the same operations.
template <class T, class Light>
T warn(const V3<T>& l, const Light& light, bool cone) {
  const GlmOps<T> ops;
  if (cone) return equation::spotFactor(ops, l, light);
  return ops.pow(ops.maxZero(ops.dot(ops.neg(l), light.spotDirection)), light.spotExponent);
}

// --- The laws, in equation.h's term ---------------------------------------------------------

// Where the light or the object chooses one of the lecture's laws, it replaces GL's (GlLaws) in
// equation.h's term: Warn's spot factor, a distance factor above, Phong's or Torrance–Sparrow's
// specular term. `v` is a Point with toEye (V̂: (0, 0, 1), or −normalize(V) for a local viewer)
// and observerDistance (d0 = ‖V‖).
template <class T>
struct LectureLaws {
  using Ops = GlmOps<T>;
  scene::SpotModel spotModel = scene::SpotModel::GL;
  scene::AttenuationModel distanceModel = scene::AttenuationModel::GL;
  scene::SpecularModel specularModel = scene::SpecularModel::Blinn;
  T roughness{}, refractiveIndex{};

  template <class Kind, class Light, class P>
  equation::Factor<T> spot(const Ops& ops, const Kind& kind, const Light& light, const P& v,
                           const V3<T>& vp) const {
    if (spotModel != scene::SpotModel::Warn) return equation::GlLaws::spot(ops, kind, light, v, vp);
    return {warn(vp, light, kind.spot), true};
  }
  template <class Kind, class Light, class P>
  equation::Factor<T> distance(const Ops& ops, const Kind& kind, const Light& light, const P& v,
                               const T& distanceSquared, const T& rsq) const {
    switch (distanceModel) {
      case scene::AttenuationModel::GL:
        break;
      case scene::AttenuationModel::InverseSquare:
        return {inverseSquare(distanceSquared), true};
      case scene::AttenuationModel::Clamped:
        return {clamped(light.k, ops.sqrt(distanceSquared), distanceSquared), true};
      case scene::AttenuationModel::Observer:
        return {observer(v.observerDistance, ops.sqrt(distanceSquared)), true};
    }
    return equation::GlLaws::distance(ops, kind, light, v, distanceSquared, rsq);
  }
  // The term, then f_i: no specular where N·L ≤ 0 (§2.14.1).
  template <class Kind, class Light, class P>
  equation::Specular<T> specular(const Ops& ops, const Kind& kind, bool localViewer,
                                 const Light& light, const P& v, const V3<T>& vp, const T& nDotVP,
                                 const T& shininess) const {
    T term(T(0));
    switch (specularModel) {
      case scene::SpecularModel::Blinn:  // ĥ as GL forms it
        term = blinn(equation::nDotHalf(ops, kind, localViewer, light, v, vp), shininess);
        break;
      case scene::SpecularModel::Phong:
        term = phong(ops.dot(reflect(v.normal, vp), v.toEye), shininess);
        break;
      case scene::SpecularModel::TorranceSparrow:
        term = torranceSparrow(v.normal, vp, v.toEye, roughness, refractiveIndex);
        break;
    }
    return {T(0), term, ops.ifPositive(nDotVP, term)};
  }
};

}  // namespace models

// One object's lighting with the models: GL's state (makeSetup) plus which model each term
// uses. Entry j of attenuation/spot belongs to entry j of lighting.lights.
template <class T>
struct ModelSetup {
  LightingSetup<T> lighting;
  std::vector<scene::AttenuationModel> attenuation;
  std::vector<scene::SpotModel> spot;
  scene::SpecularModel specular = scene::SpecularModel::Blinn;
  T roughness{T(0.3f)}, refractiveIndex{T(1.5f)};
};

// The object's models as the scene resolves them (Scene::specularModelOf, attenuationModelOf).
template <class T>
ModelSetup<T> makeModelSetup(const scene::Scene& scene, const scene::PreparedScene& prepared,
                             std::size_t objectIndex) {
  ModelSetup<T> m;
  m.lighting = makeSetup<T>(scene, prepared, objectIndex);
  for (int index : enabledLights(scene, objectIndex)) {
    const auto i = static_cast<std::size_t>(index);
    m.attenuation.push_back(scene.attenuationModelOf(i));
    m.spot.push_back(scene.lights[i].spotModel);
  }
  const scene::Object& object = scene.objects.at(objectIndex);
  m.specular = scene.specularModelOf(objectIndex);
  m.roughness = T(object.roughness);
  m.refractiveIndex = T(object.refractiveIndex);
  return m;
}

// One light's terms at one point (unclamped): the distance factor, the spot factor, N·L, the
// specular term before f_i, att and ks·Ip, and what the light adds (rgb).
template <class T>
struct ModelLightTerms {
  T distance, spot, nDotL, specularTerm;
  glm::vec<3, T> ambient, diffuse, specular;
};

template <class T>
class ModelLighting {
 public:
  // Throws std::invalid_argument when the models do not match the lights (count), a model
  // needs what the light lacks (a distance model on a directional light), or more than 8
  // lights.
  explicit ModelLighting(const ModelSetup<T>& setup);

  // As Lighting<T>::shade: eye-space position and normal, two-sided back colour.
  LitColor<T> shade(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal,
                    bool backFace) const {
    return evaluate(eyePos, eyeNormal, backFace, nullptr);
  }
  LitColor<T> terms(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal, bool backFace,
                    std::vector<ModelLightTerms<T>>& out) const {
    out.clear();
    return evaluate(eyePos, eyeNormal, backFace, &out);
  }

 private:
  using V3 = lighting_detail::V3<T>;
  using Ops = GlmOps<T>;
  struct Point : equation::Point<Ops> {
    V3 toEye;              // V̂
    T observerDistance{};  // d0 = ‖V‖, where a light uses it
  };
  // The specular term where the light's specular product on this side is non-zero (otherwise
  // it is recorded as 0).
  struct Switches {
    bool localViewer = false;
    template <class Light>
    static bool computesSpecular(const Light& light, int side) {
      return light.hasSpecular[static_cast<std::size_t>(side)];
    }
    template <class Light>
    static bool addsSpecular(const Light&, int) {
      return true;
    }
  };
  struct Models {
    scene::AttenuationModel attenuation = scene::AttenuationModel::GL;
    scene::SpotModel spot = scene::SpotModel::GL;
  };
  static const LightingSetup<T>& checked(const ModelSetup<T>& setup);
  LitColor<T> evaluate(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal, bool backFace,
                       std::vector<ModelLightTerms<T>>* record) const;

  Lighting<T> gl_;  // GL's compiled constants: the products, the lights' vectors, the sides
  std::vector<Models> models_;  // per light, as gl_'s lights
  scene::SpecularModel specular_ = scene::SpecularModel::Blinn;
  T roughness_{}, refractiveIndex_{};
  bool observer_ = false;  // some light's distance is the observer's
};

// Whether object `objectIndex` (or any object) uses a model other than GL's equation: a
// specular model other than Blinn, a distance model other than GL's on one of its lights, or
// a Warn light (evaluated by Warn's formula, which equals GL's spot factor).
bool usesModels(const scene::Scene& scene, std::size_t objectIndex);
bool usesModels(const scene::Scene& scene);

// Per object, the GL equation (Lighting<T>, specialized on the key) where the object uses
// only GL's models, ModelLighting<T> where it uses the lecture's. Throws as they do.
template <class T>
ShaderFactory<T> sceneShaders(const scene::Scene& scene, const scene::PreparedScene& prepared);

// The reference's render of any scene: render<T> when no object uses a model, else
// renderWith<T> with sceneShaders<T>. A refused setup gives RenderOutput::error.
template <class T>
RenderOutput<T> renderScene(const scene::Scene& scene, const scene::PreparedScene& prepared,
                            const RenderOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Implementation.

template <class T>
const LightingSetup<T>& ModelLighting<T>::checked(const ModelSetup<T>& setup) {
  const LightingSetup<T>& s = setup.lighting;
  if (s.lights.size() > scene::kMaxLights)
    throw std::invalid_argument("models: more than 8 lights");
  if (setup.attenuation.size() != s.lights.size() || setup.spot.size() != s.lights.size())
    throw std::invalid_argument("models: " + std::to_string(setup.attenuation.size()) +
                                " attenuation models for " + std::to_string(s.lights.size()) +
                                " lights");
  for (std::size_t i = 0; i < s.lights.size(); ++i)
    if (!lightKeyOf(s.lights[i]).positional && setup.attenuation[i] != scene::AttenuationModel::GL)
      throw std::invalid_argument("models: light " + std::to_string(i) +
                                  " is directional: it has no distance to attenuate by");
  return s;
}

template <class T>
ModelLighting<T>::ModelLighting(const ModelSetup<T>& setup)
    : gl_(checked(setup)),
      specular_(setup.specular),
      roughness_(setup.roughness),
      refractiveIndex_(setup.refractiveIndex) {
  for (std::size_t i = 0; i < setup.attenuation.size(); ++i) {
    models_.push_back({setup.attenuation[i], setup.spot[i]});
    observer_ = observer_ || setup.attenuation[i] == scene::AttenuationModel::Observer;
  }
}

template <class T>
LitColor<T> ModelLighting<T>::evaluate(const glm::vec<4, T>& eyePos,
                                       const glm::vec<3, T>& eyeNormal, bool backFace,
                                       std::vector<ModelLightTerms<T>>* record) const {
  using lighting_detail::scale;
  const Ops ops;
  const scene::LightingKey& key = gl_.key();
  const int s = key.twoSide && backFace ? 1 : 0;  // two-sided: back material and −n
  Point v =
      equation::point<Ops, Point>(ops, V3(eyePos), eyePos.w, eyeNormal, s == 1, key.localViewer);
  // The unit vector to the eye: (0, 0, 1) for GL's infinite viewer, −normalize(V) for a local
  // one (§2.14.1, p. 63); the observer's distance d0 = ‖V‖ (the eye is the origin).
  v.toEye = key.localViewer ? ops.neg(v.eyeHat) : V3(T(0), T(0), T(1));
  if (observer_) v.observerDistance = ops.sqrt(ops.dot(v.position, v.position));

  const CompiledSide<T>& side = gl_.compiledSide(s);
  Switches switches;
  switches.localViewer = key.localViewer;
  const auto sums = equation::sum(
      ops, side.sceneColor, key.separateSpecular, static_cast<int>(gl_.lightCount()),
      [&](int i, V3& col0, V3& specular) __attribute__((always_inline)) {
        const auto l = static_cast<std::size_t>(i);
        const CompiledLight<T>& light = gl_.compiledLight(l);
        const auto& prod = light.side[static_cast<std::size_t>(s)];
        models::LectureLaws<T> laws;
        laws.spotModel = models_[l].spot;
        laws.distanceModel = models_[l].attenuation;
        laws.specularModel = specular_;
        laws.roughness = roughness_;
        laws.refractiveIndex = refractiveIndex_;
        auto terms = [&](const equation::TermValues<T>& t) {
          if (!record) return;
          ModelLightTerms<T> r;
          r.distance = t.distance;
          r.spot = t.spot;
          r.nDotL = t.nDotVP;
          r.specularTerm = t.specular.term;
          r.ambient = scale(prod.ambient, t.att);
          r.diffuse = scale(prod.diffuse, t.diffuse);
          r.specular = scale(prod.specular, ops.ifPositive(t.nDotVP, t.specular.term) * t.att);
          record->push_back(r);
        };
        equation::lightTerm(ops, equation::valueKind(light.valueKind), switches, laws, light, s, v,
                            side.shininess, col0, specular, terms);
      });
  return gl_.color(sums, s);
}

extern template class ModelLighting<float>;
extern template class ModelLighting<double>;
extern template class ModelLighting<long double>;

}  // namespace lightlab::reference
