// The lecture's models beyond GL (reference/models.h): each term against values computed by
// hand; with GL's models, ModelLighting equals lighting.h's GL equation bit for bit (seeded
// random setups, and whole renders); Warn's directed source is GL's spot factor.
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/models.h"
#include "reference/renderer.h"
#include "scene/load.h"
#include "scene/prepared.h"

#include "random_setup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace lightlab::reference {
namespace {

using LD = long double;
using scene::AttenuationModel;
using scene::SpecularModel;
using scene::SpotModel;

// Float: u = 2^-24 ≈ 6e-8. A handful of roundings of unit-size values, times the condition
// number of the expression (the exponent n for a power: its relative error is n times its
// base's), gives the tolerances below; each says its own.
constexpr float kU = 0x1p-24f;

// --- The terms, by hand -------------------------------------------------------------------

TEST(ReferenceModels, PhongMirrorsLAboutN) {
  // N = z, L = (0.6, 0, 0.8): R = 2(N·L)N − L = (−0.6, 0, 0.8); with V = z, R·V = 0.8.
  const glm::dvec3 r = models::reflect(glm::dvec3(0, 0, 1), glm::dvec3(0.6, 0, 0.8));
  EXPECT_NEAR(r.x, -0.6, 1e-15);  // one product and one difference of values ≤ 1.6
  EXPECT_NEAR(r.y, 0.0, 1e-15);
  EXPECT_NEAR(r.z, 0.8, 1e-15);
  EXPECT_NEAR(models::phong(r.z, 10.0), std::pow(0.8, 10), 1e-15);
  EXPECT_EQ(models::phong(-0.3, 10.0), 0.0);  // max(R·V, 0): nothing behind the mirror
  EXPECT_EQ(models::phong(0.0, 0.0), 1.0);    // 0⁰ = 1, as GL's (N·H)^0
}

// One directional light at 45° from the normal, seen along the normal: the lecture's Phong term
// is cos^n(45°) = 2^(−n/2); GL's Blinn term at the same n is cos^n(22.5°), much larger.
template <class T = LD>
LightingSetup<T> fortyFiveDegrees(float shininess) {
  LightingSetup<T> s;
  LightEye<T> l;
  l.position = {1, 0, 1, 0};
  l.diffuse = {0, 0, 0, 1};
  l.specular = {1, 1, 1, 1};
  s.lights.push_back(l);
  s.front.ambient = s.front.diffuse = s.front.emission = {0, 0, 0, 1};
  s.front.specular = {1, 1, 1, 1};
  s.front.shininess = T(shininess);
  s.back = s.front;
  s.sceneAmbient = {0, 0, 0, 1};
  refreshKey(s);
  return s;
}

template <class T>
ModelSetup<T> withModels(LightingSetup<T> s, SpecularModel specular) {
  ModelSetup<T> m;
  m.lighting = std::move(s);
  m.attenuation.assign(m.lighting.lights.size(), AttenuationModel::GL);
  m.spot.assign(m.lighting.lights.size(), SpotModel::GL);
  m.specular = specular;
  return m;
}

TEST(ReferenceModels, PhongAndBlinnAtKnownGeometry) {
  for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
    std::vector<ModelLightTerms<LD>> terms;
    const LitColor<LD> c = ModelLighting<LD>(withModels(fortyFiveDegrees(10.0f), model))
                               .terms({0, 0, -5, 1}, {0, 0, 1}, false, terms);
    // Phong: (1/√2)^10 = 1/32; Blinn: cos(22.5°)^10 = 0.45305764084881… (hand: cos 22.5° =
    // √(2 + √2)/2 = 0.9238795325). Long double: a few roundings of 2^-64, times n = 10.
    const LD expected = model == SpecularModel::Phong ? 1.0L / 32 : 0.4530576408488159L;
    EXPECT_NEAR(double(c.primary.r), double(expected), 1e-15) << int(model);
    EXPECT_NEAR(double(terms.at(0).specularTerm), double(expected), 1e-15);
    EXPECT_NEAR(double(terms.at(0).nDotL), std::sqrt(0.5), 1e-15);
  }
  // In float: R·V carries a few u (normalize: ≈ 4u; reflect, dot: 3 more), the power n = 10
  // times that: |error| ≤ 10·8u·(1/32) ≈ 1.5e-7; 2u more for pow's own ulp.
  const LitColor<float> c =
      ModelLighting<float>(withModels(fortyFiveDegrees<float>(10.0f), SpecularModel::Phong))
          .shade({0, 0, -5, 1}, {0, 0, 1}, false);
  EXPECT_NEAR(c.primary.r, 1.0f / 32, 10 * 8 * kU / 32 + 2 * kU);
}

TEST(ReferenceModels, LocalViewerPhongUsesTheDirectionToTheEye) {
  // Local viewer: V̂ = −normalize(V). The point at (0, 0, −5) sees the eye along +z, as the
  // infinite viewer: the same 1/32. At (5, 0, −5) the eye is at 45° on the other side from L:
  // R = (−1, 0, 1)/√2 and V̂ = (−1, 0, 1)/√2 coincide, so (R·V)^n = 1.
  ModelSetup<LD> m = withModels(fortyFiveDegrees(10.0f), SpecularModel::Phong);
  m.lighting.key.localViewer = true;
  const ModelLighting<LD> l(m);
  EXPECT_NEAR(double(l.shade({0, 0, -5, 1}, {0, 0, 1}, false).primary.r), 1.0 / 32, 1e-15);
  EXPECT_NEAR(double(l.shade({5, 0, -5, 1}, {0, 0, 1}, false).primary.r), 1.0, 1e-15);
}

TEST(ReferenceModels, TorranceSparrowTermsByHand) {
  // D(α)/D(0) = exp(−tan²α/m²)/cos⁴α at α = 30°, m = 0.5: exp(−4/3)/0.5625.
  EXPECT_NEAR(models::beckmannRatio(std::cos(M_PI / 6), 0.5), 0.468617134427959, 1e-14);
  EXPECT_EQ(models::beckmannRatio(1.0, 0.3), 1.0);  // at the peak: exp(0)/1, exact
  EXPECT_EQ(models::beckmannRatio(0.0, 0.3), 0.0);  // facets at 90°: none
  // Fresnel, η = 1.5: F0 = (0.5/2.5)² = 0.04; at 60° (c = 0.5) the unpolarized mean of
  // (Rs, Rp) = (0.177, 0.0018) is 0.0891867128022128.
  EXPECT_NEAR(models::fresnel(1.0, 1.5), 0.04, 1e-16);
  EXPECT_NEAR(models::fresnelNormal(1.5), 0.04, 1e-16);
  EXPECT_NEAR(models::fresnel(0.5, 1.5), 0.08918671280221277, 1e-15);
  EXPECT_NEAR(models::fresnel(1e-9, 1.5), 1.0, 1e-8);  // grazing: total reflection
  // Masking: V = N, L at 80°: Ĥ at 40°, G = 2(N·H)(N·L)/(V·H) = 2 cos 80° (shadowed).
  const double c40 = std::cos(40 * M_PI / 180), c80 = std::cos(80 * M_PI / 180);
  EXPECT_NEAR(models::masking(c40, 1.0, c80, c40), 2 * c80, 1e-15);
  EXPECT_EQ(models::masking(1.0, 1.0, 1.0, 1.0), 1.0);  // N = L = V: nothing masked
}

TEST(ReferenceModels, TorranceSparrowIsOneAtNormalIncidenceAndMatchesTheFormula) {
  // N = L = V: F/F0 = 1, D/D(0) = 1, G = 1, N·V = 1: ks is the peak, as in Blinn's term.
  const glm::vec<3, LD> z(0, 0, 1);
  EXPECT_NEAR(double(models::torranceSparrow<LD>(z, z, z, 0.3L, 1.5L)), 1.0, 1e-15);
  // L at 45°, V = N = z, m = 0.3, η = 1.5: Ĥ at 22.5°, D/D(0) = 0.20399273205435,
  // F/F0 = 1.01093867002548, G = 1, N·V = 1: 0.20622414123788918 (computed by hand from the
  // formulas of models.h).
  const LD s = std::sqrt(0.5L);
  EXPECT_NEAR(double(models::torranceSparrow<LD>(z, {s, 0, s}, z, 0.3L, 1.5L)), 0.20622414123788918,
              1e-14);
  // The viewer below the surface: nothing.
  EXPECT_EQ(models::torranceSparrow<LD>(z, z, {1, 0, -0.1L}, 0.3L, 1.5L), 0.0L);
}

// --- Attenuation and Warn, through a positional light ---------------------------------------

// A white positional light at `light`, diffuse only, on a white diffuse point at `point` with
// normal +z; ambient 0: the colour is f_att·spot·(N·L).
ModelSetup<LD> pointLight(glm::vec3 light, AttenuationModel model, glm::vec3 k = {1, 0, 0}) {
  ModelSetup<LD> m;
  LightEye<LD> l;
  l.position = {light.x, light.y, light.z, 1};
  l.diffuse = {1, 1, 1, 1};
  l.specular = {0, 0, 0, 1};
  l.attenuation = {k.x, k.y, k.z};
  m.lighting.lights.push_back(l);
  m.lighting.front.ambient = m.lighting.front.emission = {0, 0, 0, 1};
  m.lighting.front.diffuse = {1, 1, 1, 1};
  m.lighting.back = m.lighting.front;
  m.lighting.sceneAmbient = {0, 0, 0, 1};
  refreshKey(m.lighting);
  m.attenuation = {model};
  m.spot = {SpotModel::GL};
  return m;
}

TEST(ReferenceModels, TheLecturesAttenuationFactors) {
  std::vector<ModelLightTerms<LD>> t;
  const glm::vec<4, LD> origin(0, 0, 0, 1), farPoint(0, 0, -4, 1);
  const glm::vec<3, LD> up(0, 0, 1);
  // 1/d², d = 2: 0.25 (every operation exact on powers of two).
  ModelLighting<LD>(pointLight({0, 0, 2}, AttenuationModel::InverseSquare))
      .terms(origin, up, false, t);
  EXPECT_EQ(t.at(0).distance, 0.25L);
  // min(1/(c1 + c2·d + c3·d²), 1), c = (0.25, 0.4, 0.4): at d = 0.75 the denominator is 0.775,
  // so the min gives 1; at d = 2, 1/(0.25 + 0.8 + 1.6) = 1/2.65. GL (eq. 2.4) has no min.
  const glm::vec3 k(0.25f, 0.4f, 0.4f);
  ModelLighting<LD>(pointLight({0, 0, 0.75f}, AttenuationModel::Clamped, k))
      .terms(origin, up, false, t);
  EXPECT_EQ(t.at(0).distance, 1.0L);
  ModelLighting<LD>(pointLight({0, 0, 0.75f}, AttenuationModel::GL, k)).terms(origin, up, false, t);
  EXPECT_NEAR(double(t.at(0).distance), 1 / 0.775, 1e-7);  // k in float: 0.4f = 0.4 + 6e-9
  ModelLighting<LD>(pointLight({0, 0, 2}, AttenuationModel::Clamped, k))
      .terms(origin, up, false, t);
  EXPECT_NEAR(double(t.at(0).distance), 1 / 2.65, 1e-7);
  // 1/(d0 + d): the point 4 from the eye (d0 = 4), the light 2 above it (d = 2): 1/6.
  ModelLighting<LD>(pointLight({0, 0, -2}, AttenuationModel::Observer))
      .terms(farPoint, up, false, t);
  EXPECT_NEAR(double(t.at(0).distance), 1.0 / 6, 1e-18);
  EXPECT_NEAR(double(t.at(0).diffuse.r), 1.0 / 6, 1e-18);  // N·L = 1
  // A distance model on a directional light is refused (it has no distance).
  ModelSetup<LD> directional = pointLight({0, 0, 2}, AttenuationModel::InverseSquare);
  directional.lighting.lights[0].position.w = 0;
  refreshKey(directional.lighting);
  EXPECT_THROW(ModelLighting<LD>{directional}, std::invalid_argument);
}

TEST(ReferenceModels, WarnIsCosineToTheConcentration) {
  // The source at (0, 0, 2) aimed down; the point at (2, 0, 0): γ = 45°, cos^8 γ = 1/16.
  ModelSetup<LD> m = pointLight({0, 0, 2}, AttenuationModel::GL);
  m.lighting.lights[0].spotDirection = {0, 0, -1};
  m.lighting.lights[0].spotExponent = 8;
  for (float cutoff : {90.0f, 180.0f}) {
    m.lighting.lights[0].spotCutoff = cutoff;
    m.lighting.lights[0].spotCosCutoff = spotCosCutoff<LD>(cutoff);
    refreshKey(m.lighting);
    m.spot = {SpotModel::Warn};
    std::vector<ModelLightTerms<LD>> t;
    ModelLighting<LD>(m).terms({2, 0, 0, 1}, {0, 0, 1}, false, t);
    // Warn: cos^c γ with or without the cone (cutoff 180: no cone).
    EXPECT_NEAR(double(t.at(0).spot), 1.0 / 16, 1e-17) << cutoff;
    m.spot = {SpotModel::GL};
    ModelLighting<LD>(m).terms({2, 0, 0, 1}, {0, 0, 1}, false, t);
    // GL: the same inside a cone; at cutoff 180 GL has no spot and ignores the exponent.
    EXPECT_NEAR(double(t.at(0).spot), cutoff == 180.0f ? 1.0 : 1.0 / 16, 1e-17) << cutoff;
  }
}

// --- With GL's models, GL's equation bit for bit --------------------------------------------

using test_support::Random;

// Random lights of every kind GL has (directional, positional, spot, attenuated), materials,
// viewer and two-sidedness; the same float state in T (widenSetup).
template <class T>
ModelSetup<T> randomSetup(Random& r) {
  ModelSetup<T> m;
  LightingSetup<float> s;
  s.key.localViewer = r.chance(0.5);
  s.key.twoSide = r.chance(0.5);
  s.key.separateSpecular = r.chance(0.5);
  const int n = r.integer(1, scene::kMaxLights);
  for (int i = 0; i < n; ++i) {
    LightEye<float> l;
    const bool positional = r.chance(0.6);
    l.position = positional ? glm::vec4(r.uniform(-8, 8), r.uniform(-8, 8), r.uniform(-8, 8),
                                        r.chance(0.2) ? 2.0f : 1.0f)
                            : glm::vec4(r.unit(), 0.0f);
    l.ambient = r.color();
    l.diffuse = r.color();
    l.specular = r.color();
    bool spot = r.chance(0.5);
    if (spot) {
      l.spotCutoff = r.uniform(1, 90);
      l.spotExponent = r.chance(0.2) ? 0.0f : r.uniform(0, 128);
      l.spotDirection = r.unit() * r.uniform(0.5f, 2.0f);
    }
    l.spotCosCutoff = spotCosCutoff<float>(l.spotCutoff);
    if (positional && r.chance(0.6))
      l.attenuation = {r.uniform(0.05f, 2), r.uniform(0, 1), r.uniform(0, 0.5f)};
    s.lights.push_back(l);
    m.attenuation.push_back(AttenuationModel::GL);
    // Warn where it is GL's factor: inside a cone (a cutoff of 180 has no spot in GL).
    m.spot.push_back(spot && r.chance(0.5) ? SpotModel::Warn : SpotModel::GL);
  }
  auto material = [&] {
    MaterialT<float> mt;
    mt.ambient = r.color();
    mt.diffuse = r.color();
    mt.specular = r.chance(0.2) ? glm::vec4(0, 0, 0, 1) : r.color();
    mt.emission = r.color() * 0.3f;
    mt.shininess = r.chance(0.2) ? 0.0f : r.uniform(0, 128);
    return mt;
  };
  s.front = material();
  s.back = r.chance(0.5) ? s.front : material();
  s.sceneAmbient = r.color() * 0.5f;
  m.lighting = widenSetup<T>(s);
  refreshKey(m.lighting);
  return m;
}

template <class T>
bool sameBits(const LitColor<T>& a, const LitColor<T>& b) {
  // The value bits only (long double has 6 padding bytes per element).
  constexpr std::size_t n = sizeof(T) > 10 ? 10 : sizeof(T);
  for (int c = 0; c < 4; ++c) {
    const T x[2] = {a.primary[c], a.secondary[c]}, y[2] = {b.primary[c], b.secondary[c]};
    for (int k = 0; k < 2; ++k)
      if (std::memcmp(&x[k], &y[k], n) != 0) return false;
  }
  return true;
}

template <class T>
void expectBlinnIsTheGlEquation() {
  Random r(20240613u);
  int samples = 0;
  for (int s = 0; s < 3000; ++s) {
    const ModelSetup<T> m = randomSetup<T>(r);
    const Lighting<T> gl(m.lighting);
    const ModelLighting<T> model(m);
    for (int k = 0; k < 4; ++k) {
      glm::vec<4, T> p(T(r.uniform(-5, 5)), T(r.uniform(-5, 5)), T(r.uniform(-15, -1)), T(1));
      glm::vec3 nf = r.unit();
      if (r.chance(0.1)) nf *= r.uniform(0.5f, 1.5f);  // not unit: GL_NORMALIZE off
      const glm::vec<3, T> n(T(nf.x), T(nf.y), T(nf.z));
      const bool back = r.chance(0.5);
      ASSERT_TRUE(sameBits(gl.shade(p, n, back), model.shade(p, n, back)))
          << "setup " << s << " point " << k;
      ++samples;
    }
  }
  EXPECT_EQ(samples, 12000);
}

TEST(ReferenceModels, BlinnIsTheGlEquationBitForBitInFloat) { expectBlinnIsTheGlEquation<float>(); }
TEST(ReferenceModels, BlinnIsTheGlEquationBitForBitInDouble) {
  expectBlinnIsTheGlEquation<double>();
}
TEST(ReferenceModels, BlinnIsTheGlEquationBitForBitInLongDouble) {
  expectBlinnIsTheGlEquation<long double>();
}

// --- Whole scenes -----------------------------------------------------------------------------

scene::Scene load(const std::string& name) {
  const scene::LoadResult r =
      scene::loadScene(std::string(LIGHTLAB_SOURCE_DIR) + "/app/scenes/" + name + ".toml");
  EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : r.diagnostics.front().format());
  return r.ok() ? *r.scene : scene::Scene{};
}

TEST(ReferenceModels, WarnSceneRendersAsGlsSpotBitForBit) {
  // warn.toml's lights are spot_model = "warn": renderScene evaluates Warn's formula, render
  // GL's spot factor; every pixel is the same, in float and long double.
  const scene::Scene s = load("warn");
  ASSERT_TRUE(usesModels(s));
  EXPECT_TRUE(scene::glRefusals(s).empty());  // GL renders it: its spot is Warn's model
  const scene::PreparedScene p = scene::prepare(s, 256, 72);
  RenderOptions o;
  o.threads = 1;
  const RenderOutput<float> a = renderScene<float>(s, p, o), b = render<float>(s, p, o);
  ASSERT_TRUE(a.error.empty()) << a.error;
  ASSERT_EQ(a.colorT.size(), b.colorT.size());
  EXPECT_EQ(std::memcmp(a.colorT.data(), b.colorT.data(), a.colorT.size() * sizeof(glm::vec4)), 0);
  const RenderOutput<LD> c = renderScene<LD>(s, p, o), d = render<LD>(s, p, o);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < c.colorT.size(); ++i)
    for (int k = 0; k < 4; ++k) differ += c.colorT[i][k] != d.colorT[i][k];
  EXPECT_EQ(differ, 0u);
  std::size_t lit = 0;  // the test must see light: the beams cover much of the panels
  for (const auto& px : a.colorT) lit += px.r > 0.1f;
  EXPECT_GT(lit, 1000u);
}

TEST(ReferenceModels, LectureScenesUseTheirModels) {
  // phong-vs-blinn-lecture: the Phong cells' highlights are smaller than the Blinn cells'
  // below them (same n, same light): fewer pixels above a bright level.
  const scene::Scene s = load("phong-vs-blinn-lecture");
  ASSERT_EQ(s.objects.size(), 16u);
  EXPECT_EQ(s.specularModelOf(0), SpecularModel::Phong);
  EXPECT_EQ(s.specularModelOf(4), SpecularModel::Blinn);
  EXPECT_FALSE(scene::glRefusals(s).empty());
  const scene::PreparedScene p = scene::prepare(s, 256, 256);
  RenderOptions o;
  o.threads = 1;
  const RenderOutput<float> out = renderScene<float>(s, p, o);
  ASSERT_TRUE(out.error.empty()) << out.error;
  std::array<std::size_t, 16> bright{};
  for (std::size_t i = 0; i < out.colorT.size(); ++i)
    if (out.object[i] >= 0 && out.colorT[i].r > 0.7f) ++bright[std::size_t(out.object[i])];
  for (std::size_t c = 0; c < 4; ++c) {
    EXPECT_LT(bright[c], bright[c + 4]) << "column " << c;  // near light: Phong < Blinn
    EXPECT_GT(bright[c + 4], 0u) << "column " << c;
  }
}

}  // namespace
}  // namespace lightlab::reference
