// Piglit style: one lighting term at a time, drawn by the Driver through genuine GL, probed
// away from edges, against the value the GL 2.1 specification's formula gives (§2.14.1)
// — computed here by hand in double, not by the reference renderer:
//
//   c = e_cm + a_cm·a_cs + Σ_i att_i · spot_i · (a_cm·a_cli + (n·VP_i) d_cm·d_cli
//                                               + f_i (n·ĥ_i)^s_rm s_cm·s_cli),
//   alpha = the material's diffuse alpha, every component clamped to [0, 1].
//
// The geometry makes every vertex's colour equal, so that Gouraud interpolation shows that
// colour at every interior pixel: a plane [-1,1]² at z = 0 seen from (0,0,5), with lights on
// the z axis, has its four corners at (±1, ±1, -5) in eye space, symmetric about the axis, and
// each corner's lighting uses the same magnitudes (only signs differ). The sphere test probes
// the pole, a vertex at a pixel centre.
#include "gl/backend.h"
#include "gl/driver.h"
#include "image/image.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

// Float's unit roundoff, and pbrt's bound on n rounded operations: |error| ≤ γ(n)·|value|.
constexpr double kU = 0x1p-24;
constexpr double gamma(int n) { return n * kU / (1.0 - n * kU); }

// Tolerances, derived.
// (1) Float evaluation. On any path from the inputs to a lit colour GL performs fewer than
//     48 rounded float operations (modelview transform of the vertex, 7 per component; VP =
//     P − V; normalize: dot of 3 (5), square root and reciprocal (2), scale (1); distance and
//     attenuation: 1 + 5 + 1; spot dot (5); n·VP (5); the products of up to four factors (3);
//     the sum over terms (4); interpolation in perspective: c/w interpolated, times w (4)).
//     So |GL − exact| ≤ γ(48)·Σ|term| ≈ 2.9e-6·Σ|term| (the sum of the terms' magnitudes
//     before the clamp).
// (2) Powers. llvmpipe computes x^y as exp2(y·log2 x) with polynomials (docs/llvmpipe.md); the
//     specification asks for about 1 part in 1e5 (§2.1.1), so a term with a power may be off
//     by 1e-5 of itself, plus y times the relative error of its float base (≤ γ(16): a dot
//     of 3 and two normalizations), which the power multiplies by y.
// (3) RGBA8. llvmpipe stores round-half-even(255·x') of its float colour x' (docs/llvmpipe.md;
//     measured exactly by Rgba8IsTheQuantizedFloatRender below, softpipe too): x' is within the
//     tolerance t of x, and the float product 255·x' adds at most 255·2^-24. So the byte is
//     round(255·x) exactly unless 255·x lies within 255·(t + 2^-24) of a half integer, where it may
//     be either neighbour: never off by more than one. The test asserts the byte lies in
//     [round(255(x − t) − ε), round(255(x + t) + ε)], ε = 255·2^-24, an interval of one value
//     (exact) or two (1 LSB).
struct Expected {
  glm::dvec4 rgba;   // the formula's value, clamped
  double tolerance;  // on each component, from (1) and (2)
};

double floatBound(double magnitude) { return gamma(48) * magnitude; }
double powerBound(double term, double exponent) {
  return (1e-5 + exponent * gamma(16)) * std::abs(term);
}

glm::dvec3 rgb(const glm::vec4& c) { return glm::dvec3(c); }
glm::dvec4 clamp01(glm::dvec4 c) { return glm::clamp(c, 0.0, 1.0); }
// The largest component: each component is a sum of non-negative terms, so this bounds
// every component's Σ|term|.
double largest(const glm::dvec3& v) {
  return std::max({std::abs(v.r), std::abs(v.g), std::abs(v.b)});
}

constexpr int kSize = 64;
// The plane covers pixel centres 16..47 (ortho [-2, 2]; perspective fovy 45 at distance 5
// shows ±2.07): probe 24..39, eight pixels from any edge of the plane.
constexpr int kProbeFrom = 24, kProbeTo = 39;

// A plane facing the viewer, nothing lit: no lights, zero model ambient, black material.
scene::Scene planeScene(scene::Projection projection) {
  scene::Scene s;
  s.image.width = s.image.height = kSize;
  s.camera.projection = projection;
  s.camera.ortho = {-2.0f, 2.0f, -2.0f, 2.0f};
  s.model.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  plane.front.ambient = plane.front.diffuse = {0.0f, 0.0f, 0.0f, 1.0f};
  s.objects = {plane};
  return s;
}

scene::Light blackLight(int index) {
  scene::Light light = scene::defaultLight(index);
  light.ambient = light.diffuse = light.specular = {0.0f, 0.0f, 0.0f, 1.0f};
  return light;
}

const char* formatName(PixelFormat f) { return f == PixelFormat::RGBA32F ? "RGBA32F" : "RGBA8"; }

// Draws `s` in both buffer formats and probes pixels [from, to]² against `expected`.
void probe(const scene::Scene& s, const Expected& expected, const std::string& what,
           int from = kProbeFrom, int to = kProbeTo) {
  const scene::PreparedScene prepared = scene::prepare(s);
  for (PixelFormat format : {PixelFormat::RGBA32F, PixelFormat::RGBA8}) {
    SCOPED_TRACE(what + " in " + formatName(format));
    BackendOptions options;
    options.driver = processDriver();
    options.width = s.image.width;
    options.height = s.image.height;
    options.format = format;
    BackendResult made = createBackend(options);
    ASSERT_TRUE(made.backend) << made.error;
    const DrawResult drawn = Driver(*made.backend).draw(s, prepared);
    ASSERT_TRUE(drawn.ok()) << drawn.error;
    const int w = s.image.width;
    std::vector<float> floats(std::size_t(w) * s.image.height * 4);
    std::vector<unsigned char> bytes(floats.size());
    made.backend->readPixels(floats.data());
    if (format == PixelFormat::RGBA8) made.backend->readPixels8(bytes.data());

    double maxError = 0;
    int failures = 0, exactBytes = 0, byteProbes = 0;
    for (int y = from; y <= to; ++y) {
      for (int x = from; x <= to; ++x) {
        const std::size_t at = (std::size_t(y) * w + x) * 4;
        bool bad = false;
        for (int c = 0; c < 4; ++c) {
          const double want = expected.rgba[c];
          if (format == PixelFormat::RGBA32F) {
            const double error = std::abs(double(floats[at + c]) - want);
            maxError = std::max(maxError, error);
            bad = bad || !(error <= expected.tolerance);
          } else {
            const double slack = 255.0 * kU;
            const double lo =
                std::nearbyint(255.0 * std::clamp(want - expected.tolerance, 0.0, 1.0) - slack);
            const double hi =
                std::nearbyint(255.0 * std::clamp(want + expected.tolerance, 0.0, 1.0) + slack);
            const int got = bytes[at + c];
            bad = bad || got < lo || got > hi;
            ++byteProbes;
            exactBytes += got == std::nearbyint(255.0 * want) ? 1 : 0;
          }
        }
        if (bad && ++failures <= 5) {
          char text[256];
          if (format == PixelFormat::RGBA32F)
            std::snprintf(text, sizeof text,
                          "Probe color at (%d,%d)\n  Expected: %.9g %.9g %.9g %.9g (± %.3g)\n"
                          "  Observed: %.9g %.9g %.9g %.9g",
                          x, y, expected.rgba.r, expected.rgba.g, expected.rgba.b, expected.rgba.a,
                          expected.tolerance, floats[at], floats[at + 1], floats[at + 2],
                          floats[at + 3]);
          else
            std::snprintf(text, sizeof text,
                          "Probe color at (%d,%d)\n  Expected: %.3f %.3f %.3f %.3f (·255)\n"
                          "  Observed: %d %d %d %d",
                          x, y, 255 * expected.rgba.r, 255 * expected.rgba.g, 255 * expected.rgba.b,
                          255 * expected.rgba.a, bytes[at], bytes[at + 1], bytes[at + 2],
                          bytes[at + 3]);
          ADD_FAILURE() << text;
        }
      }
    }
    EXPECT_EQ(failures, 0);
    if (format == PixelFormat::RGBA32F)
      std::printf("[ measured ] %-28s %s: max |GL - formula| = %.3g, tolerance %.3g\n",
                  what.c_str(), formatName(format), maxError, expected.tolerance);
    else
      std::printf("[ measured ] %-28s %s: %d of %d bytes equal round(255·x)\n", what.c_str(),
                  formatName(format), exactBytes, byteProbes);
  }
}

class GlTerms : public testing::TestWithParam<scene::Projection> {
 protected:
  std::string name(const std::string& term) const {
    return term + (GetParam() == scene::Projection::Ortho ? " (ortho)" : " (perspective)");
  }
};

// Scene ambient × material ambient + light ambient × material ambient.
TEST_P(GlTerms, AmbientOnly) {
  scene::Scene s = planeScene(GetParam());
  s.model.ambient = {0.2f, 0.3f, 0.1f, 1.0f};
  scene::Light light = blackLight(0);
  light.ambient = {0.3f, 0.6f, 0.9f, 1.0f};
  s.lights = {light};
  s.objects[0].front.ambient = {0.5f, 0.25f, 0.75f, 1.0f};
  const glm::dvec3 ma = rgb(s.objects[0].front.ambient);
  const glm::dvec3 c = rgb(s.model.ambient) * ma + rgb(light.ambient) * ma;
  probe(s, {clamp01(glm::dvec4(c, 1.0)), floatBound(largest(c))}, name("ambient"));
}

// A directional light at a known angle to the plane's normal: n·VP = (3,0,4)/5 · (0,0,1) = 0.8.
TEST_P(GlTerms, DiffuseOnly) {
  scene::Scene s = planeScene(GetParam());
  scene::Light light = blackLight(0);
  light.position = {3.0f, 0.0f, 4.0f, 0.0f};
  light.diffuse = {0.9f, 0.8f, 0.7f, 1.0f};
  s.lights = {light};
  s.objects[0].front.diffuse = {0.5f, 0.6f, 0.7f, 0.6f};  // alpha: the diffuse alpha
  const double nDotL = 4.0 / 5.0;
  const glm::dvec3 c = nDotL * rgb(light.diffuse) * rgb(s.objects[0].front.diffuse);
  probe(s, {clamp01(glm::dvec4(c, double(0.6f))), floatBound(largest(c))}, name("diffuse"));
}

// Infinite viewer, directional light: ĥ = normalize(VP + (0,0,1)) = normalize(0.6, 0, 1.8),
// so n·ĥ = 1.8 / sqrt(3.6); f = 1 since n·VP ≠ 0.
TEST_P(GlTerms, SpecularOnly) {
  scene::Scene s = planeScene(GetParam());
  scene::Light light = blackLight(0);
  light.position = {3.0f, 0.0f, 4.0f, 0.0f};
  light.specular = {1.0f, 0.9f, 0.8f, 1.0f};
  s.lights = {light};
  s.objects[0].front.specular = {0.7f, 0.8f, 0.9f, 1.0f};
  s.objects[0].front.shininess = 20.0f;
  const double nDotH = 1.8 / std::sqrt(3.6);
  const glm::dvec3 c =
      std::pow(nDotH, 20.0) * rgb(light.specular) * rgb(s.objects[0].front.specular);
  probe(s, {clamp01(glm::dvec4(c, 1.0)), floatBound(largest(c)) + powerBound(largest(c), 20)},
        name("specular"));
}

// No lights at all: the emission alone (lighting on, zero scene ambient).
TEST_P(GlTerms, EmissionOnly) {
  scene::Scene s = planeScene(GetParam());
  s.objects[0].front.emission = {0.3f, 0.5f, 0.7f, 1.0f};
  const glm::dvec3 c = rgb(s.objects[0].front.emission);
  probe(s, {clamp01(glm::dvec4(c, 1.0)), floatBound(largest(c))}, name("emission"));
}

// A positional light 2 above the plane's centre, (0,0,-3) in eye space: every corner is at
// d = sqrt(1 + 1 + 4) = sqrt(6), with n·VP = 2/sqrt(6). The attenuation scales the light's
// ambient and diffuse alike.
TEST_P(GlTerms, Attenuation) {
  scene::Scene s = planeScene(GetParam());
  scene::Light light = blackLight(0);
  light.position = {0.0f, 0.0f, -3.0f, 1.0f};
  light.ambient = {0.2f, 0.2f, 0.2f, 1.0f};
  light.diffuse = {1.0f, 1.0f, 1.0f, 1.0f};
  light.attenuation = {0.5f, 0.25f, 0.125f};
  s.lights = {light};
  s.objects[0].front.ambient = {0.5f, 0.5f, 0.5f, 1.0f};
  s.objects[0].front.diffuse = {0.8f, 0.6f, 0.4f, 1.0f};
  const double d = std::sqrt(6.0);
  const double att = 1.0 / (0.5 + 0.25 * d + 0.125 * d * d);
  const glm::dvec3 c = att * (rgb(light.ambient) * rgb(s.objects[0].front.ambient) +
                              (2.0 / d) * rgb(light.diffuse) * rgb(s.objects[0].front.diffuse));
  probe(s, {clamp01(glm::dvec4(c, 1.0)), floatBound(largest(c))}, name("attenuation"));
  // the test can fail: the unattenuated light is brighter than the tolerance allows
  ASSERT_GT((1.0 / att - 1.0) * largest(c), 100 * floatBound(largest(c)));
}

// A spot at (0,0,-3) pointing down -z: each corner is at cos θ = 2/sqrt(6) (θ = 35.26°) from
// the axis, so inside a 45° cutoff (spot = (2/sqrt 6)^4 = 4/9) and outside a 30° one (spot
// = 0: the light's ambient goes too, §2.14.1). The scene ambient shows in both.
scene::Scene spotScene(scene::Projection projection, float cutoff) {
  scene::Scene s = planeScene(projection);
  s.model.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  scene::Light light = blackLight(0);
  light.position = {0.0f, 0.0f, -3.0f, 1.0f};
  light.ambient = {0.2f, 0.2f, 0.2f, 1.0f};
  light.diffuse = {1.0f, 0.9f, 0.8f, 1.0f};
  light.spotDirection = {0.0f, 0.0f, -1.0f};
  light.spotExponent = 4.0f;
  light.spotCutoff = cutoff;
  s.lights = {light};
  s.objects[0].front.ambient = {0.5f, 0.5f, 0.5f, 1.0f};
  s.objects[0].front.diffuse = {0.8f, 0.6f, 0.4f, 1.0f};
  return s;
}

TEST_P(GlTerms, SpotInsideTheCone) {
  const scene::Scene s = spotScene(GetParam(), 45.0f);
  const scene::Light& light = s.lights[0];
  const scene::Material& m = s.objects[0].front;
  const double d = std::sqrt(6.0);
  const double spot = std::pow(2.0 / d, 4.0);  // 4/9
  const glm::dvec3 lightTerm = spot * (rgb(light.ambient) * rgb(m.ambient) +
                                       (2.0 / d) * rgb(light.diffuse) * rgb(m.diffuse));
  const glm::dvec3 c = rgb(s.model.ambient) * rgb(m.ambient) + lightTerm;
  probe(s,
        {clamp01(glm::dvec4(c, 1.0)), floatBound(largest(c)) + powerBound(largest(lightTerm), 4)},
        name("spot inside"));
}

TEST_P(GlTerms, SpotOutsideTheCone) {
  const scene::Scene s = spotScene(GetParam(), 30.0f);
  const glm::dvec3 c = rgb(s.model.ambient) * rgb(s.objects[0].front.ambient);
  probe(s, {clamp01(glm::dvec4(c, 1.0)), floatBound(largest(c))}, name("spot outside"));
}

// Local viewer: ĥ = normalize(VP + normalize(−V)) at a corner V = (1, 1, −5), with VP =
// (0,0,1); the infinite viewer would give ĥ = (0,0,1) and n·ĥ = 1.
TEST_P(GlTerms, LocalViewer) {
  scene::Scene s = planeScene(GetParam());
  s.model.localViewer = true;
  scene::Light light = blackLight(0);
  light.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  s.lights = {light};
  s.objects[0].front.specular = {0.9f, 0.8f, 0.7f, 1.0f};
  s.objects[0].front.shininess = 10.0f;
  const glm::dvec3 toEye = glm::normalize(glm::dvec3(-1.0, -1.0, 5.0));
  const glm::dvec3 h = glm::normalize(glm::dvec3(0.0, 0.0, 1.0) + toEye);
  const glm::dvec3 c = std::pow(h.z, 10.0) * rgb(s.objects[0].front.specular);
  const double tolerance = floatBound(largest(c)) + powerBound(largest(c), 10);
  probe(s, {clamp01(glm::dvec4(c, 1.0)), tolerance}, name("local viewer"));
  // the test can fail: the infinite viewer's value is far outside the tolerance
  ASSERT_GT(std::abs(0.9 - c.r), 100 * tolerance);
}

// The plane turned 180° about y shows its back. With two-sided lighting the back material is
// lit with the reversed normal, (0,0,1)·VP = 1; without it the front material is lit with
// the front normal, facing away: n·VP < 0, no diffuse (§2.14.1).
scene::Scene backFacing(scene::Projection projection, bool twoSide) {
  scene::Scene s = planeScene(projection);
  s.model.ambient = {0.2f, 0.2f, 0.2f, 1.0f};
  s.model.twoSide = twoSide;
  scene::Light light = blackLight(0);
  light.diffuse = {1.0f, 1.0f, 1.0f, 1.0f};
  s.lights = {light};
  scene::Object& plane = s.objects[0];
  plane.rotate = scene::Rotation{180.0f, {0.0f, 1.0f, 0.0f}};
  plane.front.ambient = {0.5f, 0.5f, 0.5f, 1.0f};
  plane.front.diffuse = {0.9f, 0.1f, 0.1f, 1.0f};
  plane.back = scene::Material{};
  plane.back->ambient = {0.25f, 0.25f, 0.25f, 1.0f};
  plane.back->diffuse = {0.1f, 0.6f, 0.3f, 0.5f};
  plane.back->specular = {0.0f, 0.0f, 0.0f, 1.0f};
  return s;
}

TEST_P(GlTerms, TwoSidedBackFace) {
  const scene::Scene s = backFacing(GetParam(), true);
  const scene::Material& back = *s.objects[0].back;
  const glm::dvec3 c = rgb(s.model.ambient) * rgb(back.ambient) + rgb(back.diffuse);
  probe(s, {clamp01(glm::dvec4(c, double(back.diffuse.a))), floatBound(largest(c))},
        name("two-sided back"));
}

TEST_P(GlTerms, OneSidedBackFace) {
  const scene::Scene s = backFacing(GetParam(), false);
  const scene::Material& front = s.objects[0].front;
  const glm::dvec3 c = rgb(s.model.ambient) * rgb(front.ambient);
  probe(s, {clamp01(glm::dvec4(c, double(front.diffuse.a))), floatBound(largest(c))},
        name("one-sided back"));
}

// A world-space light is placed under the view: seen from (5,0,0), the world's +x is the eye's
// +z and its +z the eye's −x, so the world direction (4,0,3) is (−3,0,4) in eye space; the
// plane, turned 90° about y to face the camera, has n·VP = 4/5 (0.6 if the light were taken
// in eye space).
TEST_P(GlTerms, WorldSpaceLight) {
  scene::Scene s = planeScene(GetParam());
  s.camera.eye = {5.0f, 0.0f, 0.0f};
  s.objects[0].rotate = scene::Rotation{90.0f, {0.0f, 1.0f, 0.0f}};
  s.objects[0].front.diffuse = {0.5f, 0.6f, 0.7f, 1.0f};
  scene::Light light = blackLight(0);
  light.position = {4.0f, 0.0f, 3.0f, 0.0f};
  light.space = scene::LightSpace::World;
  light.diffuse = {1.0f, 1.0f, 1.0f, 1.0f};
  s.lights = {light};
  const glm::dvec3 c = 0.8 * rgb(s.objects[0].front.diffuse);
  const double tolerance = floatBound(largest(c));
  probe(s, {clamp01(glm::dvec4(c, 1.0)), tolerance}, name("world-space light"));
  ASSERT_GT(0.2 * 0.5, 100 * tolerance);  // eye space would give 0.6·d, far outside
}

// A sphere: the pole (0,0,1) is a vertex; an odd image puts it on the centre of pixel
// (31, 31), where the interpolated colour is the pole's. n·VP = 0.8 as for the plane.
TEST_P(GlTerms, DiffuseOnSpherePole) {
  scene::Scene s = planeScene(GetParam());
  s.image.width = s.image.height = 63;
  s.objects[0].mesh = scene::MeshSpec{};  // the default sphere, 32 × 16
  s.objects[0].front.diffuse = {0.5f, 0.6f, 0.7f, 1.0f};
  scene::Light light = blackLight(0);
  light.position = {3.0f, 0.0f, 4.0f, 0.0f};
  light.diffuse = {1.0f, 1.0f, 1.0f, 1.0f};
  s.lights = {light};
  const glm::dvec3 c = 0.8 * rgb(s.objects[0].front.diffuse);
  probe(s, {clamp01(glm::dvec4(c, 1.0)), floatBound(largest(c))}, name("diffuse sphere pole"), 31,
        31);
}

// Measured fact behind (3): an RGBA8 render is exactly image::quantize of the same scene's
// RGBA32F render (round half to even of the float product 255·x, saturated), for smooth and
// flat shading, so the 8-bit path adds no error of its own (e.g. 0.3f gives 76, as
// nearbyint(0.3f·255.0f) = nearbyint(76.5f) does, though 0.3f·255 = 76.500003 exactly).
TEST(GlTermsBytes, Rgba8IsTheQuantizedFloatRender) {
  for (scene::Shade shade : {scene::Shade::Smooth, scene::Shade::Flat}) {
    scene::Scene s;
    s.image.width = 128;
    s.image.height = 96;
    s.render.shade = shade;
    s.model.colorControl = scene::ColorControl::SeparateSpecular;
    scene::Light key = scene::defaultLight(0);
    key.position = {1.0f, 1.0f, 1.0f, 0.0f};
    scene::Light point = scene::defaultLight(1);
    point.position = {0.0f, 2.0f, 2.0f, 1.0f};
    point.diffuse = {0.7f, 0.5f, 0.3f, 1.0f};
    point.specular = {1.0f, 1.0f, 1.0f, 1.0f};
    point.attenuation = {1.0f, 0.2f, 0.0f};
    s.lights = {key, point};
    scene::Object sphere;
    sphere.translate = {-1.0f, 0.0f, 0.0f};
    sphere.front.specular = {0.8f, 0.8f, 0.8f, 1.0f};
    sphere.front.shininess = 30.0f;
    scene::Object torus;
    torus.mesh.kind = scene::MeshKind::Torus;
    torus.translate = {1.2f, 0.0f, 0.0f};
    torus.rotate = scene::Rotation{50.0f, {1.0f, 0.0f, 0.0f}};
    torus.front.diffuse = {0.3f, 0.8f, 0.4f, 1.0f};
    torus.front.emission = {0.3f, 0.0f, 0.0f, 1.0f};
    s.objects = {sphere, torus};
    const scene::PreparedScene prepared = scene::prepare(s);
    std::vector<unsigned char> bytes(std::size_t(s.image.width) * s.image.height * 4);
    image::Image floats(s.image.width, s.image.height);
    for (PixelFormat format : {PixelFormat::RGBA32F, PixelFormat::RGBA8}) {
      BackendOptions options;
      options.driver = processDriver();
      options.width = s.image.width;
      options.height = s.image.height;
      options.format = format;
      BackendResult made = createBackend(options);
      ASSERT_TRUE(made.backend) << made.error;
      ASSERT_TRUE(Driver(*made.backend).draw(s, prepared).ok());
      if (format == PixelFormat::RGBA32F)
        made.backend->readPixels(floats.pixels.data());
      else
        made.backend->readPixels8(bytes.data());
    }
    const image::Image8 quantized = image::quantize(floats);
    int differ = 0, lit = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      differ += bytes[i] != quantized.pixels[i] ? 1 : 0;
      lit += i % 4 == 1 && bytes[i] > 0 ? 1 : 0;
    }
    EXPECT_EQ(differ, 0) << (shade == scene::Shade::Flat ? "flat" : "smooth");
    EXPECT_GT(lit, s.image.width * s.image.height / 10);  // two lit objects, not a blank frame
  }
}

INSTANTIATE_TEST_SUITE_P(Projections, GlTerms,
                         testing::Values(scene::Projection::Ortho, scene::Projection::Perspective),
                         [](const testing::TestParamInfo<scene::Projection>& info) {
                           return info.param == scene::Projection::Ortho ? "Ortho" : "Perspective";
                         });

}  // namespace
}  // namespace lightlab::gl
