// The lecture's illumination models beyond GL (chapter 7; docs/models.md), for any scalar T
// (float, double, long double), as a ShaderFactory for renderWith<T>:
//   specular  Blinn's (N·H)^n (GL's, §2.14.1), Phong's cos^n(R, V) (7.2), Torrance–Sparrow's
//             microfacet term with roughness, Fresnel and masking (7.4);
//   distance  GL's 1/(k0 + k1·d + k2·d²) (eq. 2.4), the lecture's 1/d², min(1/(c1 + c2·d +
//             c3·d²), 1) and 1/(d0 + d) with d0 the distance to the observer (7.2);
//   spot      GL's spot factor, and Warn's directed source cos^c γ (7.4), which is the same
//             factor: GL's spot exponent is Warn's concentration c.
// Everything else is GL's equation, evaluated in the order lighting.h evaluates it (Mesa's),
// so that with GL's models (blinn, gl, gl or warn) ModelLighting gives lighting.h's result bit
// for bit (tests/unit/reference_models_test.cpp). Phong shading is the renderer's
// (shade = "phong": the interpolated normal, renormalized, lit per pixel).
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
// (−VP ⊙ ŝ)^e inside the cutoff, e = c; the operations here are lighting.h's spotFactor's, so
// the two agree bit for bit.
template <class T>
T warn(const V3<T>& l, const V3<T>& axisUnit, T concentration, bool cone, T cosCutoff) {
  using Ops = ScalarOps<T>;
  const T cosGamma = lighting_detail::dotGpu(lighting_detail::neg(l), axisUnit);
  const T falloff = Ops::pow(Ops::maxZero(cosGamma), concentration);
  return cone ? Ops::ifAtLeast(cosGamma, cosCutoff, falloff) : falloff;
}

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
  struct Light {
    bool positional = false, spot = false, attenuated = false;  // as lightKeyOf
    scene::AttenuationModel attenuationModel = scene::AttenuationModel::GL;
    scene::SpotModel spotModel = scene::SpotModel::GL;
    V3 position, direction, halfInfinite, spotDirection, k;
    T cosCutoff{}, spotExponent{};
    std::array<V3, 2> ambient, diffuse, specular;  // light × material, front and back
    std::array<bool, 2> hasSpecular{};
  };
  struct Side {
    V3 sceneColor;
    T alpha{}, shininess{};
  };
  LitColor<T> evaluate(const glm::vec<4, T>& eyePos, const glm::vec<3, T>& eyeNormal, bool backFace,
                       std::vector<ModelLightTerms<T>>* record) const;

  scene::LightingKey key_;
  scene::SpecularModel specular_ = scene::SpecularModel::Blinn;
  T roughness_{}, refractiveIndex_{};
  std::vector<Light> lights_;
  std::array<Side, 2> sides_{};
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
ModelLighting<T>::ModelLighting(const ModelSetup<T>& setup)
    : key_(setup.lighting.key),
      specular_(setup.specular),
      roughness_(setup.roughness),
      refractiveIndex_(setup.refractiveIndex) {
  using namespace lighting_detail;
  using Ops = ScalarOps<T>;
  const LightingSetup<T>& s = setup.lighting;
  if (s.lights.size() > scene::kMaxLights)
    throw std::invalid_argument("models: more than 8 lights");
  if (setup.attenuation.size() != s.lights.size() || setup.spot.size() != s.lights.size())
    throw std::invalid_argument("models: " + std::to_string(setup.attenuation.size()) +
                                " attenuation models for " + std::to_string(s.lights.size()) +
                                " lights");
  for (int side = 0; side < 2; ++side) {
    const MaterialT<T>& m = side == 0 ? s.front : s.back;
    Side& out = sides_[static_cast<std::size_t>(side)];
    // a_cs·a_cm + e_cm, in lighting.h's order (STATE_LIGHTMODEL_SCENECOLOR).
    const V3 ambient = mul(rgb(s.sceneAmbient), rgb(m.ambient));
    const V3 emission = rgb(m.emission);
    out.sceneColor = V3(ambient.x + emission.x, ambient.y + emission.y, ambient.z + emission.z);
    out.alpha = Ops::clampUnit(m.diffuse.w);  // A = alpha of d_cm (§2.14.1, p. 63)
    out.shininess = m.shininess;
  }
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const LightEye<T>& l = s.lights[i];
    Light c;
    const scene::LightKey kind = lightKeyOf(l);
    c.positional = kind.positional;
    c.spot = kind.spot;
    c.attenuated = kind.attenuated;
    c.attenuationModel = setup.attenuation[i];
    c.spotModel = setup.spot[i];
    if (!c.positional && c.attenuationModel != scene::AttenuationModel::GL)
      throw std::invalid_argument("models: light " + std::to_string(i) +
                                  " is directional: it has no distance to attenuate by");
    const V3 p = rgb(l.position);
    if (c.positional) {
      c.position = scale(p, T(1) / l.position.w);  // light.c: 1/w, then multiply
    } else {
      c.direction = normalizeCpu(p);
      c.halfInfinite =
          normalizeCpu(V3(c.direction.x + T(0), c.direction.y + T(0), c.direction.z + T(1)));
    }
    c.spotDirection = normalizeCpu(l.spotDirection);  // ŝ (_NormSpotDirection)
    c.cosCutoff = l.spotCosCutoff;
    c.spotExponent = l.spotExponent;
    c.k = l.attenuation;
    for (int side = 0; side < 2; ++side) {
      const MaterialT<T>& m = side == 0 ? s.front : s.back;
      const auto j = static_cast<std::size_t>(side);
      c.ambient[j] = mul(rgb(l.ambient), rgb(m.ambient));  // STATE_LIGHTPROD
      c.diffuse[j] = mul(rgb(l.diffuse), rgb(m.diffuse));
      c.specular[j] = mul(rgb(l.specular), rgb(m.specular));
      c.hasSpecular[j] =
          c.specular[j].x != T(0) || c.specular[j].y != T(0) || c.specular[j].z != T(0);
    }
    lights_.push_back(c);
  }
}

template <class T>
LitColor<T> ModelLighting<T>::evaluate(const glm::vec<4, T>& eyePos,
                                       const glm::vec<3, T>& eyeNormal, bool backFace,
                                       std::vector<ModelLightTerms<T>>* record) const {
  using namespace lighting_detail;
  using Ops = ScalarOps<T>;
  using scene::AttenuationModel;
  using scene::SpecularModel;
  const int side = key_.twoSide && backFace ? 1 : 0;  // two-sided: back material and −n
  V3 v(eyePos.x, eyePos.y, eyePos.z);
  if (eyePos.w != T(1)) v = scale(v, T(1) / eyePos.w);  // V as a point
  const V3 n = side == 1 ? neg(eyeNormal) : eyeNormal;
  const Side& material = sides_[static_cast<std::size_t>(side)];

  // The unit vector to the eye: (0, 0, 1) for GL's infinite viewer, −normalize(V) for a local
  // one (§2.14.1, p. 63); the observer's distance d0 = ‖V‖ (the eye is the origin).
  const V3 eyeHat = key_.localViewer ? normalizeGpu(v) : V3(T(0));
  const V3 toEye = key_.localViewer ? neg(eyeHat) : V3(T(0), T(0), T(1));
  T observerDistance(T(0));
  for (const Light& l : lights_)
    if (l.attenuationModel == AttenuationModel::Observer) {
      observerDistance = Ops::sqrt(dotGpu(v, v));
      break;
    }

  V3 col0 = material.sceneColor;
  V3 col1(T(0));
  V3& specularSum = key_.separateSpecular ? col1 : col0;
  for (const Light& l : lights_) {
    V3 vp = l.direction;  // VP, unit
    T distanceSquared(T(1)), rsq(T(1));
    if (l.positional) {
      const V3 d = sub(l.position, v);  // VP = P − V
      distanceSquared = dotGpu(d, d);
      rsq = rsqrt(distanceSquared);
      vp = scale(d, rsq);
    }
    // spot_i: GL's factor, or Warn's cos^c γ (the same operations).
    T spot(T(1));
    if (l.spotModel == scene::SpotModel::Warn) {
      spot = models::warn(vp, l.spotDirection, l.spotExponent, l.spot, l.cosCutoff);
    } else if (l.spot) {  // lighting.h's spotFactor: DP3(−VP, ŝ), the cone test, POW
      const T d = dotGpu(neg(vp), l.spotDirection);
      spot = Ops::ifAtLeast(d, l.cosCutoff, Ops::pow(Ops::maxZero(d), l.spotExponent));
    }
    // f_att: GL's (eq. 2.4, as llvmpipe evaluates it) or the lecture's.
    T distance(T(1));
    switch (l.attenuationModel) {
      case AttenuationModel::GL:
        if (l.attenuated) distance = distanceAttenuation(l.k, distanceSquared, rsq);
        break;
      case AttenuationModel::InverseSquare:
        distance = models::inverseSquare(distanceSquared);
        break;
      case AttenuationModel::Clamped:
        distance = models::clamped(l.k, Ops::sqrt(distanceSquared), distanceSquared);
        break;
      case AttenuationModel::Observer:
        distance = models::observer(observerDistance, Ops::sqrt(distanceSquared));
        break;
    }
    // att·spot: an absent factor is an exact 1, and multiplying by it changes no bit.
    const T att = distance * spot;
    const T nDotVP = dotGpu(n, vp);
    const T diffuse = Ops::maxZero(nDotVP) * att;  // (n ⊙ VP)·att
    const auto j = static_cast<std::size_t>(side);
    mad(col0, att, l.ambient[j]);      // att·a_cm·a_cli
    mad(col0, diffuse, l.diffuse[j]);  // (n ⊙ VP)·d_cm·d_cli
    T term(T(0));
    if (l.hasSpecular[j]) {
      switch (specular_) {
        case SpecularModel::Blinn: {
          V3 h;  // ĥ as lighting.h forms it
          if (key_.localViewer)
            h = normalizeGpu(sub(vp, eyeHat));
          else if (l.positional)
            h = normalizeGpu(V3(vp.x + T(0), vp.y + T(0), vp.z + T(1)));
          else
            h = l.halfInfinite;
          term = models::blinn(dotGpu(n, h), material.shininess);
          break;
        }
        case SpecularModel::Phong:
          term = models::phong(dotGpu(models::reflect(n, vp), toEye), material.shininess);
          break;
        case SpecularModel::TorranceSparrow:
          term = models::torranceSparrow(n, vp, toEye, roughness_, refractiveIndex_);
          break;
      }
      // f_i: no specular where N·L ≤ 0 (§2.14.1), then att; s_cm·s_cli.
      mad(specularSum, Ops::ifPositive(nDotVP, term) * att, l.specular[j]);
    }
    if (record) {
      ModelLightTerms<T> t;
      t.distance = distance;
      t.spot = spot;
      t.nDotL = nDotVP;
      t.specularTerm = term;
      t.ambient = scale(l.ambient[j], att);
      t.diffuse = scale(l.diffuse[j], diffuse);
      t.specular = scale(l.specular[j], Ops::ifPositive(nDotVP, term) * att);
      record->push_back(t);
    }
  }
  // Clamped to [0, 1] (§2.14.6); c_sec = (0, 0, 0, 1) unless separate specular.
  LitColor<T> r;
  r.primary = glm::vec<4, T>(Ops::clampUnit(col0.x), Ops::clampUnit(col0.y), Ops::clampUnit(col0.z),
                             material.alpha);
  r.secondary = key_.separateSpecular
                    ? glm::vec<4, T>(Ops::clampUnit(col1.x), Ops::clampUnit(col1.y),
                                     Ops::clampUnit(col1.z), T(1))
                    : glm::vec<4, T>(T(0), T(0), T(0), T(1));
  return r;
}

extern template class ModelLighting<float>;
extern template class ModelLighting<double>;
extern template class ModelLighting<long double>;

}  // namespace lightlab::reference
