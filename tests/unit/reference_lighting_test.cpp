// The lighting equation (OpenGL 2.1 §2.14.1) one term at a time, against values worked out by
// hand here (piglit's habit): each test turns on one term and computes the expected colour in
// long double from the same T inputs, so the tolerance covers only the rounding of the path
// under test. u = 2^-p is T's unit roundoff; each tolerance counts the rounded operations.
#include "reference/lighting.h"
#include "reference/lighting_setup.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lightlab::reference {
namespace {

using LD = long double;

template <class T>
constexpr LD unitRoundoff() {
  return static_cast<LD>(std::numeric_limits<T>::epsilon()) / 2;
}

template <class T>
glm::vec<4, T> v4(LD x, LD y, LD z, LD w = 1) {
  return glm::vec<4, T>(T(x), T(y), T(z), T(w));
}
template <class T>
glm::vec<3, T> v3(LD x, LD y, LD z) {
  return glm::vec<3, T>(T(x), T(y), T(z));
}

// A light that contributes nothing until a test gives it colours.
template <class T>
LightEye<T> darkLight(glm::vec<4, T> position) {
  LightEye<T> l;
  l.position = position;
  l.ambient = v4<T>(0, 0, 0);
  l.diffuse = v4<T>(0, 0, 0);
  l.specular = v4<T>(0, 0, 0);
  return l;
}

template <class T>
MaterialT<T> blackMaterial() {
  MaterialT<T> m;
  m.ambient = v4<T>(0, 0, 0);
  m.diffuse = v4<T>(0, 0, 0);
  m.specular = v4<T>(0, 0, 0);
  m.emission = v4<T>(0, 0, 0);
  m.shininess = T(0);
  return m;
}

template <class T>
LightingSetup<T> setupOf(std::vector<LightEye<T>> lights, MaterialT<T> front,
                         bool localViewer = false, bool twoSide = false, bool separate = false) {
  LightingSetup<T> s;
  s.key.localViewer = localViewer;
  s.key.twoSide = twoSide;
  s.key.separateSpecular = separate;
  s.lights = std::move(lights);
  s.front = front;
  s.back = front;
  s.sceneAmbient = v4<T>(0, 0, 0);
  refreshKey(s);
  return s;
}

template <class T>
const glm::vec<4, T> kOrigin(T(0), T(0), T(0), T(1));

// |actual − expected| ≤ tol per channel, rgb and alpha.
template <class T>
void expectColor(const glm::vec<4, T>& actual, LD r, LD g, LD b, LD a, LD tol, const char* what) {
  const LD e[4] = {r, g, b, a};
  for (int c = 0; c < 4; ++c)
    EXPECT_LE(std::fabs(static_cast<LD>(actual[c]) - e[c]), tol)
        << what << " channel " << c << ": expected " << static_cast<double>(e[c]) << ", observed "
        << static_cast<double>(actual[c]);
}

template <class T>
class LightingTerm : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, long double>;
TYPED_TEST_SUITE(LightingTerm, Scalars);

TYPED_TEST(LightingTerm, EmissionOnly) {
  using T = TypeParam;
  MaterialT<T> m = blackMaterial<T>();
  m.emission = v4<T>(0.1, 0.25, 0.5, 1);
  m.diffuse = v4<T>(0, 0, 0, 0.75);
  const auto c = shade(setupOf<T>({}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  // c = e_cm: a_cs = 0 makes a_cs·a_cm an exact 0 and 0 + e exact; tol 1 rounding for safety.
  const LD tol = unitRoundoff<T>();
  expectColor(c.primary, LD(m.emission.x), LD(m.emission.y), LD(m.emission.z), 0.75L, tol,
              "primary");
  expectColor(c.secondary, 0, 0, 0, 1, 0, "secondary");
}

TYPED_TEST(LightingTerm, SceneAmbientOnly) {
  using T = TypeParam;
  LightingSetup<T> s = setupOf<T>({}, blackMaterial<T>());
  s.front.ambient = v4<T>(0.5, 0.5, 0.25);
  s.back = s.front;
  s.sceneAmbient = v4<T>(0.2, 0.4, 0.6);
  const auto c = shade(s, kOrigin<T>, v3<T>(0, 0, 1), false);
  // a_cm·a_cs: one product (u relative), + 0 exact.
  const LD tol = 2 * unitRoundoff<T>();
  expectColor(c.primary, LD(s.sceneAmbient.x) * 0.5L, LD(s.sceneAmbient.y) * 0.5L,
              LD(s.sceneAmbient.z) * 0.25L, 1, tol, "primary");
}

TYPED_TEST(LightingTerm, LightAmbientIgnoresGeometry) {
  using T = TypeParam;
  // Directional light behind the surface: diffuse and specular vanish, ambient stays.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, -1, 0));
  l.ambient = v4<T>(0.5, 0.25, 1);
  MaterialT<T> m = blackMaterial<T>();
  m.ambient = v4<T>(0.4, 0.8, 0.2);
  const auto c = shade(setupOf<T>({l}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  // a_cm·a_cli: product u, accumulation onto 0 exact.
  const LD tol = 2 * unitRoundoff<T>();
  expectColor(c.primary, 0.5L * LD(m.ambient.x), 0.25L * LD(m.ambient.y), LD(m.ambient.z), 1, tol,
              "primary");
}

TYPED_TEST(LightingTerm, DiffuseOnly) {
  using T = TypeParam;
  // VP = (1, 2, 2)/3, n = (0, 0, 1): n·VP = 2/3.
  LightEye<T> l = darkLight<T>(v4<T>(1, 2, 2, 0));
  l.diffuse = v4<T>(1, 0.5, 0.25);
  MaterialT<T> m = blackMaterial<T>();
  m.diffuse = v4<T>(0.6, 0.6, 0.6, 1);
  const auto c = shade(setupOf<T>({l}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  // |P|² = 9 and √9 exact; 1/3 (u), ×2 (u): n·VP = 2/3 within 2u; d_cli·d_cm (u), × (u),
  // + 0 exact: relative 4u, ≤ 5u absolute on values ≤ 1.
  const LD tol = 5 * unitRoundoff<T>();
  const LD f = 2.0L / 3.0L;
  expectColor(c.primary, f * LD(m.diffuse.x), f * 0.5L * LD(m.diffuse.y),
              f * 0.25L * LD(m.diffuse.z), 1, tol, "primary");

  // The same light behind the surface: n ⊙ VP = max(n·VP, 0) = 0.
  const auto back = shade(setupOf<T>({l}, m), kOrigin<T>, v3<T>(0, 0, -1), false);
  expectColor(back.primary, 0, 0, 0, 1, 0, "behind");
}

TYPED_TEST(LightingTerm, SpecularInfiniteViewer) {
  using T = TypeParam;
  // Directional light on +z: ĥ = normalize((0,0,1) + (0,0,1)) = (0,0,1) exactly; n·ĥ = n_z.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 1, 0));
  l.specular = v4<T>(1, 0.5, 0.25);
  MaterialT<T> m = blackMaterial<T>();
  m.specular = v4<T>(0.5, 0.5, 0.5);
  m.shininess = T(10);
  const glm::vec<3, T> n = v3<T>(0, 0.6, 0.8);
  const auto c = shade(setupOf<T>({l}, m), kOrigin<T>, n, false);
  // pow ≤ 1 ulp (2u), product of colours u, × u, + 0 exact: 4u relative.
  const LD p = std::pow(LD(n.z), 10.0L);
  const LD tol = 5 * unitRoundoff<T>();
  expectColor(c.primary, p * 0.5L, p * 0.25L, p * 0.125L, 1, tol, "primary");
}

TYPED_TEST(LightingTerm, SpecularNeedsTheLitSide) {
  using T = TypeParam;
  // n·VP < 0 while n·ĥ > 0: f_i = 0 removes the specular term (§2.14.1, p. 63).
  LightEye<T> l = darkLight<T>(v4<T>(0, -1, 0.1, 0));
  l.specular = v4<T>(1, 1, 1);
  MaterialT<T> m = blackMaterial<T>();
  m.specular = v4<T>(1, 1, 1);
  m.shininess = T(1);
  const glm::vec<3, T> n = v3<T>(0, 0.6, 0.8);
  const auto t = terms(setupOf<T>({l}, m), kOrigin<T>, n, false);
  ASSERT_EQ(t.lights.size(), 1u);
  EXPECT_LT(t.lights[0].nDotL, T(0));
  EXPECT_GT(t.lights[0].nDotH, T(0.1));
  expectColor(t.result.primary, 0, 0, 0, 1, 0, "primary");
}

TYPED_TEST(LightingTerm, LocalViewerAgainstInfinite) {
  using T = TypeParam;
  // Light on +z (directional), n = (0,0,1), vertex V = (1, 0, -1).
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 1, 0));
  l.specular = v4<T>(1, 1, 1);
  MaterialT<T> m = blackMaterial<T>();
  m.specular = v4<T>(1, 0.5, 0.25);
  m.shininess = T(2);
  const glm::vec<4, T> V = v4<T>(1, 0, -1, 1);
  const glm::vec<3, T> n = v3<T>(0, 0, 1);
  // Infinite viewer: ĥ = (0,0,1), (n·ĥ)^2 = 1 exactly.
  const auto inf = shade(setupOf<T>({l}, m), V, n, false);
  expectColor(inf.primary, 1, 0.5, 0.25, 1, 2 * unitRoundoff<T>(), "infinite viewer");
  // Local viewer: VP_e = (−1, 0, 1)/√2, ĥ ∝ VP + VP_e, n·ĥ = cos 22.5°, (n·ĥ)² = (2 + √2)/4.
  const auto local = shade(setupOf<T>({l}, m, true), V, n, false);
  // normalize(V): ≈ 4u per component; ĥ: its own normalize ≈ 5u, on a sum of rounded terms;
  // n·ĥ within ≈ 10u relative, squared 20u, pow 2u, colour products 2u: tol 32u.
  const LD p = (2.0L + std::sqrt(2.0L)) / 4.0L;
  const LD tol = 32 * unitRoundoff<T>();
  expectColor(local.primary, p, p * 0.5L, p * 0.25L, 1, tol, "local viewer");
}

TYPED_TEST(LightingTerm, DistanceAttenuation) {
  using T = TypeParam;
  // Light at (0,0,2) written with w = 2 (P/w), vertex at the origin, n = (0,0,1):
  // d = 2, att = 1/(k0 + k1·2 + k2·4) = 1/3 for k = (1, 0.5, 0.25).
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 4, 2));
  l.ambient = v4<T>(0.3, 0.3, 0.3);
  l.diffuse = v4<T>(1, 1, 1);
  l.attenuation = v3<T>(1, 0.5, 0.25);
  MaterialT<T> m = blackMaterial<T>();
  m.ambient = v4<T>(1, 1, 1);
  m.diffuse = v4<T>(0.9, 0.6, 0.3);
  const LightingSetup<T> s = setupOf<T>({l}, m);
  ASSERT_TRUE(s.key.lights[0].attenuated);
  const auto c = shade(s, kOrigin<T>, v3<T>(0, 0, 1), false);
  // Every step up to att is exact (powers of two, 1 + 1 + 1 = 3); 1/3 (u); ambient att·0.3
  // (2u incl. the light×material product), diffuse (1·att)·d (2u), two sums (2u): 6u.
  const LD att = 1.0L / 3.0L;
  const LD amb = att * LD(T(0.3));
  const LD tol = 6 * unitRoundoff<T>();
  expectColor(c.primary, amb + att * LD(m.diffuse.x), amb + att * LD(m.diffuse.y),
              amb + att * LD(m.diffuse.z), 1, tol, "primary");

  const auto t = terms(s, kOrigin<T>, v3<T>(0, 0, 1), false);
  EXPECT_LE(std::fabs(LD(t.lights[0].attenuation) - 1.0L / 3.0L), unitRoundoff<T>());
  EXPECT_EQ(t.lights[0].spot, T(1));  // no spot: the factor is exactly 1
}

TYPED_TEST(LightingTerm, HomogeneousVertex) {
  using T = TypeParam;
  // Vertex (1, 0, 0, 2) is the point (0.5, 0, 0); light at (0, 0, 2); k = (0, 1, 0): att = 1/d.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 2, 1));
  l.diffuse = v4<T>(1, 1, 1);
  l.attenuation = v3<T>(0, 1, 0);
  MaterialT<T> m = blackMaterial<T>();
  m.diffuse = v4<T>(1, 1, 1);
  const auto c = shade(setupOf<T>({l}, m), v4<T>(1, 0, 0, 2), v3<T>(0, 0, 1), false);
  // VP = (−0.5, 0, 2), d² = 4.25: n·VP̂ = 2/d, att = 1/d, product 2/4.25. Rounded steps:
  // 1/sqrt (2u), VP·rsq (u), 1/rsq (u), rd and the dot (3u), 1/den (u), products (3u): 16u.
  const LD f = 2.0L / 4.25L;
  const LD tol = 16 * unitRoundoff<T>();
  expectColor(c.primary, f, f, f, 1, tol, "primary");
}

TYPED_TEST(LightingTerm, SpotInsideOutsideAndOff) {
  using T = TypeParam;
  // Light at (0,0,1) pointing down −z; vertex (1,0,0); n = (0,0,1).
  // −VP·ŝ = 1/√2 (45° off the axis); n·VP = 1/√2.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 1, 1));
  l.ambient = v4<T>(0.25, 0.25, 0.25);
  l.diffuse = v4<T>(1, 1, 1);
  l.spotDirection = v3<T>(0, 0, -1);
  l.spotExponent = T(2);
  MaterialT<T> m = blackMaterial<T>();
  m.ambient = v4<T>(1, 1, 1);
  m.diffuse = v4<T>(1, 1, 1);
  const glm::vec<4, T> V = v4<T>(1, 0, 0, 1);
  const glm::vec<3, T> n = v3<T>(0, 0, 1);
  const LD r = 1.0L / std::sqrt(2.0L);
  // VP̂ within 3u per component; spot dot 3u; squared (pow) 8u; n·VP 3u; products 3u: 16u.
  const LD tol = 16 * unitRoundoff<T>();

  l.spotCutoff = T(30);  // cos 30° ≈ 0.866 > 0.707: outside, the light adds nothing at all
  l.spotCosCutoff = spotCosCutoff<T>(30.0f);
  auto c = shade(setupOf<T>({l}, m), V, n, false);
  expectColor(c.primary, 0, 0, 0, 1, 0, "outside the cone");

  l.spotCutoff = T(60);  // cos 60° = 0.5 < 0.707: inside, spot = (1/√2)² = 1/2
  l.spotCosCutoff = spotCosCutoff<T>(60.0f);
  c = shade(setupOf<T>({l}, m), V, n, false);
  const LD inside = 0.5L * (0.25L + r);
  expectColor(c.primary, inside, inside, inside, 1, tol, "inside the cone");

  l.spotCutoff = T(180);  // no spot whatever the exponent: spot_i = 1
  l.spotExponent = T(50);
  l.spotCosCutoff = spotCosCutoff<T>(180.0f);
  const LightingSetup<T> off = setupOf<T>({l}, m);
  EXPECT_FALSE(off.key.lights[0].spot);
  c = shade(off, V, n, false);
  expectColor(c.primary, 0.25L + r, 0.25L + r, 0.25L + r, 1, tol, "cutoff 180");
}

TYPED_TEST(LightingTerm, EdgeOfTheConeIsInside) {
  using T = TypeParam;
  // Cutoff 90, VP ⟂ ŝ exactly: −VP·ŝ = 0 ≥ cos 90° = 0, inside (the spec's ≥); exponent 0
  // gives 0⁰ = 1. Mesa tests cos < dot (SLT) and would give 0 here: see docs/lighting.md.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 1, 1));
  l.diffuse = v4<T>(1, 1, 1);
  l.spotDirection = v3<T>(1, 0, 0);
  l.spotCutoff = T(90);
  l.spotCosCutoff = spotCosCutoff<T>(90.0f);
  EXPECT_EQ(l.spotCosCutoff, T(0));
  MaterialT<T> m = blackMaterial<T>();
  m.diffuse = v4<T>(1, 1, 1);
  const auto c = shade(setupOf<T>({l}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  // VP = (0,0,1) exactly, everything exact: n·VP = 1, spot = 1.
  expectColor(c.primary, 1, 1, 1, 1, unitRoundoff<T>(), "edge of the cone");
}

TYPED_TEST(LightingTerm, DirectionalSpot) {
  using T = TypeParam;
  // The spot factor applies to directional lights too (§2.14.1, p. 63): P_pliV = −VP.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 1, 0));
  l.ambient = v4<T>(0.5, 0.5, 0.5);
  l.diffuse = v4<T>(0.5, 0.5, 0.5);
  l.spotCutoff = T(10);
  l.spotCosCutoff = spotCosCutoff<T>(10.0f);
  l.spotExponent = T(3);
  MaterialT<T> m = blackMaterial<T>();
  m.ambient = v4<T>(1, 1, 1);
  m.diffuse = v4<T>(1, 1, 1);
  l.spotDirection = v3<T>(0, 0, -1);  // along the light: −VP·ŝ = 1, spot = 1
  auto c = shade(setupOf<T>({l}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  expectColor(c.primary, 1, 1, 1, 1, 2 * unitRoundoff<T>(), "aimed");
  l.spotDirection = v3<T>(1, 0, 0);  // across: outside, no ambient either
  c = shade(setupOf<T>({l}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  expectColor(c.primary, 0, 0, 0, 1, 0, "across");
}

TYPED_TEST(LightingTerm, TwoSidedBackFace) {
  using T = TypeParam;
  // Light from −z; n = (0,0,1) faces away, −n faces it.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, -1, 0));
  l.diffuse = v4<T>(1, 1, 1);
  MaterialT<T> front = blackMaterial<T>();
  front.diffuse = v4<T>(0.8, 0.8, 0.8, 1);
  MaterialT<T> back = blackMaterial<T>();
  back.diffuse = v4<T>(0.25, 0.5, 0.75, 0.5);
  back.emission = v4<T>(0.125, 0, 0);
  LightingSetup<T> s = setupOf<T>({l}, front, false, true);
  s.back = back;
  const glm::vec<3, T> n = v3<T>(0, 0, 1);
  const LD tol = 2 * unitRoundoff<T>();  // one product per channel, one sum
  auto c = shade(s, kOrigin<T>, n, true);
  expectColor(c.primary, 0.125L + LD(back.diffuse.x), LD(back.diffuse.y), LD(back.diffuse.z), 0.5,
              tol, "back face, two-sided");
  c = shade(s, kOrigin<T>, n, false);
  expectColor(c.primary, 0, 0, 0, 1, 0, "front face");
  s.key.twoSide = false;  // one-sided: the back face gets the front colour, lit with n
  c = shade(s, kOrigin<T>, n, true);
  expectColor(c.primary, 0, 0, 0, 1, 0, "back face, one-sided");
}

TYPED_TEST(LightingTerm, SeparateSpecular) {
  using T = TypeParam;
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 1, 0));
  l.diffuse = v4<T>(0.5, 0.5, 0.5);
  l.specular = v4<T>(1, 1, 1);
  MaterialT<T> m = blackMaterial<T>();
  m.diffuse = v4<T>(1, 1, 1);
  m.specular = v4<T>(0.25, 0.5, 0.75);
  m.shininess = T(4);
  const glm::vec<3, T> n = v3<T>(0, 0, 1);  // n·VP = n·ĥ = 1: every power is exactly 1
  const LD tol = 2 * unitRoundoff<T>();
  const auto single = shade(setupOf<T>({l}, m), kOrigin<T>, n, false);
  expectColor(single.primary, 0.75, 1, 1, 1, tol, "single colour");  // 0.5 + spec, clamped
  expectColor(single.secondary, 0, 0, 0, 1, 0, "single colour secondary");
  const auto separate = shade(setupOf<T>({l}, m, false, false, true), kOrigin<T>, n, false);
  expectColor(separate.primary, 0.5, 0.5, 0.5, 1, tol, "separate primary");
  expectColor(separate.secondary, 0.25, 0.5, 0.75, 1, tol, "separate secondary");
}

TYPED_TEST(LightingTerm, ZeroToTheZeroIsOne) {
  using T = TypeParam;
  // Shininess 0: (n ⊙ ĥ)^0 = 1 even where n·ĥ ≤ 0, as long as n·VP > 0 (f_i).
  LightEye<T> l = darkLight<T>(v4<T>(1, 0, 0, 0));
  l.specular = v4<T>(1, 1, 1);
  MaterialT<T> m = blackMaterial<T>();
  m.specular = v4<T>(0.25, 0.5, 0.75);
  const glm::vec<3, T> n = v3<T>(0.6, 0, -0.8);  // n·VP = 0.6, n·ĥ = −0.2/√2
  const LightingSetup<T> s = setupOf<T>({l}, m);
  const auto t = terms(s, kOrigin<T>, n, false);
  EXPECT_LT(t.lights[0].nDotH, T(0));
  EXPECT_EQ(t.lights[0].specularPower, T(1));
  expectColor(t.result.primary, 0.25, 0.5, 0.75, 1, unitRoundoff<T>(), "shininess 0");
  m.shininess = T(5);  // any positive exponent: 0^5 = 0
  const auto c = shade(setupOf<T>({l}, m), kOrigin<T>, n, false);
  expectColor(c.primary, 0, 0, 0, 1, 0, "shininess 5");
}

TYPED_TEST(LightingTerm, Clamps) {
  using T = TypeParam;
  MaterialT<T> m = blackMaterial<T>();
  m.emission = v4<T>(2, -1, 0.5);
  m.diffuse = v4<T>(0, 0, 0, 1.5);
  auto c = shade(setupOf<T>({}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  expectColor(c.primary, 1, 0, 0.5, 1, 0, "above, below, inside");
  m.diffuse = v4<T>(0, 0, 0, -0.5);
  c = shade(setupOf<T>({}, m), kOrigin<T>, v3<T>(0, 0, 1), false);
  EXPECT_EQ(c.primary.w, T(0));
  // Separate specular: the secondary colour is clamped on its own.
  LightEye<T> l = darkLight<T>(v4<T>(0, 0, 1, 0));
  l.specular = v4<T>(3, -2, 0.5);
  m.specular = v4<T>(1, 1, 1);
  m.shininess = T(1);
  c = shade(setupOf<T>({l}, m, false, false, true), kOrigin<T>, v3<T>(0, 0, 1), false);
  expectColor(c.secondary, 1, 0, 0.5, 1, 0, "secondary");
}

TYPED_TEST(LightingTerm, TermsSumToTheResult) {
  using T = TypeParam;
  LightEye<T> a = darkLight<T>(v4<T>(1, 2, 3, 1));
  a.ambient = v4<T>(0.1, 0.2, 0.3);
  a.diffuse = v4<T>(0.7, 0.6, 0.5);
  a.specular = v4<T>(0.9, 0.9, 0.9);
  a.attenuation = v3<T>(0.5, 0.1, 0.01);
  LightEye<T> b = darkLight<T>(v4<T>(-1, 1, 1, 0));
  b.diffuse = v4<T>(0.3, 0.3, 0.3);
  b.specular = v4<T>(0.5, 0.5, 0.5);
  MaterialT<T> m = blackMaterial<T>();
  m.ambient = v4<T>(0.2, 0.2, 0.2);
  m.diffuse = v4<T>(0.8, 0.4, 0.2, 1);
  m.specular = v4<T>(0.5, 0.5, 0.5);
  m.emission = v4<T>(0.05, 0, 0);
  m.shininess = T(20);
  LightingSetup<T> s = setupOf<T>({a, b}, m);
  s.sceneAmbient = v4<T>(0.2, 0.2, 0.2);
  const glm::vec<4, T> V = v4<T>(0.3, -0.2, -4);
  const glm::vec<3, T> n = v3<T>(0.36, 0.48, 0.8);
  const Lighting<T> lighting(s);
  const auto t = lighting.terms(V, n, false);
  const auto c = lighting.shade(V, n, false);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(t.result.primary[i], c.primary[i]);  // the same operations: the same bits
    EXPECT_EQ(t.result.secondary[i], c.secondary[i]);
  }
  // Summing the reported terms reproduces the colour up to the sums' own rounding
  // (≤ 8 additions of terms ≤ 1: 8u).
  for (int ch = 0; ch < 3; ++ch) {
    LD sum = LD(t.emission[ch]) + LD(t.sceneAmbient[ch]);
    for (const auto& l : t.lights)
      sum += LD(l.ambient[ch]) + LD(l.diffuse[ch]) + LD(l.specular[ch]);
    sum = std::min(std::max(sum, 0.0L), 1.0L);
    EXPECT_NEAR(static_cast<double>(sum), static_cast<double>(c.primary[ch]),
                static_cast<double>(8 * unitRoundoff<T>()));
  }
  EXPECT_EQ(t.lights[1].attenuation, T(1));  // directional: att = 1
}

// The key is Scene::key's, derived once in the scene: Lighting compiles its kernels from it
// without checking it against the values (no second derivation), and shadeGeneric decides from
// the values. Only the count must agree: entry j of the enabled keys is light j.
TEST(LightingKey, KernelsFollowTheKeyAndGenericTheValues) {
  LightEye<float> l = darkLight<float>(v4<float>(0, 0, 1, 1));
  l.specular = v4<float>(1, 1, 1);
  MaterialT<float> m = blackMaterial<float>();
  m.specular = v4<float>(1, 1, 1);
  const LightingSetup<float> s = setupOf<float>({l}, m);
  const glm::vec3 up(0, 0, 1);  // n = ĥ at the origin under the light at (0, 0, 1): (n·ĥ)^0 = 1
  EXPECT_EQ(Lighting<float>(s).shade(kOrigin<float>, up, false).primary.r, 1.0f);
  LightingSetup<float> noSpecular = s;
  noSpecular.key.specular = false;
  const Lighting<float> without(noSpecular);
  EXPECT_EQ(without.shade(kOrigin<float>, up, false).primary.r, 0.0f);         // no specular kernel
  EXPECT_EQ(without.shadeGeneric(kOrigin<float>, up, false).primary.r, 1.0f);  // the values'
  LightingSetup<float> extra = s;
  extra.key.lights[3].enabled = true;
  EXPECT_THROW(Lighting<float>{extra}, std::invalid_argument);
}

TEST(SpotCosCutoff, FloatIsMesasAndWiderIsExact) {
  // Mesa: cosf of the angle rounded to float; a negative result becomes 0.
  const float c30 = std::cos(static_cast<float>(30.0 * 3.14159265358979323846 / 180.0));
  EXPECT_EQ(spotCosCutoff<float>(30.0f), c30);
  EXPECT_EQ(spotCosCutoff<float>(90.0f), 0.0f);   // cosf(float(π/2)) = −4.4e-8 → 0
  EXPECT_EQ(spotCosCutoff<float>(180.0f), 0.0f);  // unused: cutoff 180 is no spot
  // long double: cos 60° = 1/2 to within a few long double ulps (cosl, π rounded: ≤ 4u_ld).
  EXPECT_NEAR(static_cast<double>(spotCosCutoff<long double>(60.0f) - 0.5L), 0.0,
              4.0 * std::numeric_limits<long double>::epsilon());
  EXPECT_EQ(spotCosCutoff<long double>(90.0f), 0.0L);
}

TEST(MakeSetup, LightsAsGLStoresThem) {
  scene::Scene sc;
  sc.model.ambient = glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
  sc.model.twoSide = true;
  scene::Light eyeLight;  // eye space: stored as given
  eyeLight.position = glm::vec4(1.0f, 2.0f, 3.0f, 1.0f);
  eyeLight.diffuse = glm::vec4(1.0f);
  eyeLight.spotCutoff = 45.0f;
  eyeLight.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  scene::Light skipped;  // not on for the object
  skipped.diffuse = glm::vec4(0.5f);
  scene::Light worldLight;  // world space: transformed by the view, in float
  worldLight.space = scene::LightSpace::World;
  worldLight.position = glm::vec4(0.3f, 5.0f, -2.0f, 1.0f);
  worldLight.spotDirection = glm::vec3(0.1f, -1.0f, 0.2f);
  worldLight.attenuation = glm::vec3(1.0f, 0.5f, 0.0f);
  sc.lights = {eyeLight, skipped, worldLight};
  scene::Object object;
  object.front.specular = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  object.lights = std::vector<int>{2, 0};  // listed out of order: GL's order is 0, 2
  sc.objects = {object};
  scene::PreparedScene prepared;
  prepared.eyeFromWorld =
      glm::lookAt(glm::vec3(3.0f, 4.0f, 5.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));

  const LightingSetup<float> f = makeSetup<float>(sc, prepared, 0);
  ASSERT_EQ(f.lights.size(), 2u);
  EXPECT_EQ(f.key.lightCount, 2);
  EXPECT_TRUE(f.key.lights[0].enabled && f.key.lights[2].enabled && !f.key.lights[1].enabled);
  EXPECT_TRUE(f.key.twoSide);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f.lights[0].position[i], eyeLight.position[i]);
  EXPECT_EQ(f.lights[0].spotCosCutoff, spotCosCutoff<float>(45.0f));
  const glm::vec4 p = transformPointLikeMesa(prepared.eyeFromWorld, worldLight.position);
  const glm::vec3 d = transformDirectionLikeMesa(prepared.eyeFromWorld, worldLight.spotDirection);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f.lights[1].position[i], p[i]);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(f.lights[1].spotDirection[i], d[i]);
  // Against glm's own product: the same value up to float rounding of 4-term sums (|p| ≤ 8,
  // |m| ≤ 1: ≤ 4 · 8 · 2^-24 · a few ≈ 1e-5).
  const glm::vec4 g = prepared.eyeFromWorld * worldLight.position;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.lights[1].position[i], g[i], 1e-5f);
  EXPECT_EQ(f.lights[1].position.w, 1.0f);  // an affine view keeps w exactly
  // The material, back = front when absent, scene ambient.
  EXPECT_EQ(f.front.specular.x, 0.5f);
  EXPECT_EQ(f.back.specular.x, 0.5f);
  EXPECT_EQ(f.sceneAmbient.y, 0.2f);
  // long double: the same float state, exactly, except the exact cosine.
  const LightingSetup<long double> t = makeSetup<long double>(sc, prepared, 0);
  EXPECT_EQ(t.lights[1].position.x, static_cast<long double>(p.x));
  EXPECT_NEAR(static_cast<double>(t.lights[0].spotCosCutoff), std::sqrt(0.5), 1e-15);
  EXPECT_NO_THROW(Lighting<float>{f});
}

}  // namespace
}  // namespace lightlab::reference
