// The fast path (reference/fast_render.h, RenderPath::Fast, the default) against the scalar
// path (RenderPath::Scalar), bit for bit: every buffer (image, RGBA8 bytes, colours in T,
// object, triangle, facing, depth, eye position and normal) and the fragment count. Equality,
// not a tolerance: both evaluate the same operations in the same order, and the fast path's
// order of triangles per pixel is the submission order, so no rounding may differ. Also: the
// same bits for any thread count and for both builds of the kernels (AVX2 + FMA, baseline), and
// the batch lighting equal to Lighting<float>::shade over random setups.
#include "reference/fast_lighting.h"
#include "reference/lighting.h"
#include "reference/renderer.h"
#include "scene/load.h"
#include "scene/prepared.h"

#include "random_setup.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace lightlab::reference {
namespace {

// Value bytes of one element: long double carries 6 padding bytes that no operation defines.
template <class T>
constexpr std::size_t kValueBytes = sizeof(T) > 10 ? 10 : sizeof(T);

template <class T>
bool sameValues(const T* a, const T* b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (std::memcmp(&a[i], &b[i], kValueBytes<T>) != 0) return false;
  return true;
}

template <class T, class V>
std::size_t firstDifference(const std::vector<V>& a, const std::vector<V>& b) {
  const std::size_t perElement = sizeof(V) / sizeof(T);
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i)
    if (!sameValues(reinterpret_cast<const T*>(&a[i]), reinterpret_cast<const T*>(&b[i]),
                    perElement))
      return i;
  return a.size() == b.size() ? std::size_t(-1) : n;
}

// Every buffer of two outputs, bit for bit; the first difference is reported as (x, y).
template <class T>
void expectIdentical(const RenderOutput<T>& a, const RenderOutput<T>& b, const std::string& what) {
  ASSERT_TRUE(a.error.empty()) << what << ": " << a.error;
  ASSERT_TRUE(b.error.empty()) << what << ": " << b.error;
  ASSERT_EQ(a.width, b.width) << what;
  ASSERT_EQ(a.height, b.height) << what;
  auto where = [&](std::size_t pixel) {
    if (pixel == std::size_t(-1)) return std::string("none");
    // Appended piecewise: GCC 12 warns falsely on "(" + std::string (PR105329).
    std::string at = "(";
    at += std::to_string(pixel % std::size_t(a.width));
    at += ", ";
    at += std::to_string(pixel / std::size_t(a.width));
    at += ")";
    return at;
  };
  EXPECT_EQ(firstDifference<float>(a.color.pixels, b.color.pixels), std::size_t(-1))
      << what << ": image, first at value "
      << firstDifference<float>(a.color.pixels, b.color.pixels);
  EXPECT_EQ(a.color8.pixels, b.color8.pixels) << what << ": RGBA8";
  EXPECT_EQ(firstDifference<T>(a.colorT, b.colorT), std::size_t(-1))
      << what << ": colorT at " << where(firstDifference<T>(a.colorT, b.colorT));
  EXPECT_EQ(a.object, b.object) << what << ": object";
  EXPECT_EQ(a.triangle, b.triangle) << what << ": triangle";
  EXPECT_EQ(a.frontFacing, b.frontFacing) << what << ": facing";
  EXPECT_EQ(a.depth, b.depth) << what << ": depth";
  EXPECT_EQ(firstDifference<T>(a.eyePosition, b.eyePosition), std::size_t(-1))
      << what << ": eye position at " << where(firstDifference<T>(a.eyePosition, b.eyePosition));
  EXPECT_EQ(firstDifference<T>(a.eyeNormal, b.eyeNormal), std::size_t(-1))
      << what << ": eye normal at " << where(firstDifference<T>(a.eyeNormal, b.eyeNormal));
  EXPECT_EQ(a.fragments, b.fragments) << what << ": fragments";
}

template <class T>
void expectPathsAgree(const scene::Scene& s, const scene::PreparedScene& p, RenderOptions o,
                      const std::string& what) {
  o.path = RenderPath::Scalar;
  const RenderOutput<T> scalar = render<T>(s, p, o);
  o.path = RenderPath::Fast;
  const RenderOutput<T> fast = render<T>(s, p, o);
  expectIdentical(scalar, fast, what);
}

std::vector<scene::Scene> gallery() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(LIGHTLAB_SOURCE_DIR "/app/scenes"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<scene::Scene> scenes;
  for (const auto& f : files) {
    scene::LoadResult r = scene::loadScene(f.string());
    if (!r.scene) continue;  // the scene tests report a broken file
    r.scene->name = f.stem().string();
    scenes.push_back(std::move(*r.scene));
  }
  return scenes;
}

scene::Scene parse(const std::string& text) {
  scene::LoadResult r = scene::parseScene(text, "fast-test.toml");
  if (!r.scene) ADD_FAILURE() << r.diagnostics.front().format();
  return r.scene ? *r.scene : scene::Scene();
}

// Perspective, a floor through the near plane and past every screen edge, objects cut by the
// screen edges and the near plane, two-sided with a back material, separate specular, local
// viewer, a spot, an attenuated and a directional light: every clipping and attribute path.
const char* const kClippedScene = R"(
[image]
width = 200
height = 150
background = [0.1, 0.2, 0.3]
[camera]
eye = [0.0, 0.6, 3.0]
center = [0.0, 0.0, 0.0]
fov_y = 60.0
near = 0.5
far = 40.0
[model]
two_side = true
local_viewer = true
color_control = "separate_specular"
[render]
normalize = "normalize"
[[lights]]
position = [1.0, 2.0, 2.0, 1.0]
diffuse = [0.9, 0.8, 0.7]
specular = [1.0, 1.0, 1.0]
attenuation = [1.0, 0.1, 0.02]
spot_cutoff = 50.0
spot_exponent = 6.0
spot_direction = [-0.3, -0.8, -1.0]
[[lights]]
position = [-1.0, 1.0, 1.0, 0.0]
diffuse = [0.3, 0.4, 0.5]
specular = [0.5, 0.5, 0.5]
[[objects]]
mesh = "plane"
divisions = 12
scale = [30.0, 30.0, 1.0]
rotate = [-90.0, 1.0, 0.0, 0.0]
translate = [0.0, -1.0, 0.0]
[objects.material]
diffuse = [0.6, 0.6, 0.6]
specular = [0.4, 0.4, 0.4]
shininess = 20.0
[[objects]]
mesh = "sphere"
slices = 24
stacks = 12
translate = [1.9, 0.1, 0.0]
[objects.material]
specular = [0.8, 0.8, 0.8]
shininess = 40.0
[[objects]]
mesh = "cylinder"
slices = 20
stacks = 4
rotate = [70.0, 1.0, 0.2, 0.0]
translate = [-0.4, 0.1, 2.3]
scale = [0.5, 0.5, 1.5]
[objects.material]
diffuse = [0.2, 0.7, 0.3]
[objects.back_material]
diffuse = [0.8, 0.1, 0.1]
[[objects]]
mesh = "torus"
translate = [-1.6, 0.8, -1.0]
rotate = [30.0, 0.0, 1.0, 0.0]
)";

// One quad covering most of a 512² image: edge values beyond 2²⁹ (the 64-bit coverage path),
// triangles across many tiles.
const char* const kLargeTriangles = R"(
[image]
width = 512
height = 384
[camera]
projection = "ortho"
ortho = [-1.2, 1.2, -1.1, 1.1]
[[lights]]
position = [0.3, 0.4, 1.0, 1.0]
attenuation = [0.5, 0.2, 0.0]
[[objects]]
mesh = "plane"
rotate = [20.0, 0.3, 1.0, 0.0]
[objects.material]
specular = [1.0, 1.0, 1.0]
shininess = 8.0
)";

TEST(FastPath, GalleryIsBitIdenticalToTheScalarPath) {
  const std::vector<scene::Scene> scenes = gallery();
  ASSERT_GT(scenes.size(), 20u);
  for (const scene::Scene& s : scenes) {
    const scene::PreparedScene p = scene::prepare(s, 160, 120);  // not square: orientation
    RenderOptions o;
    expectPathsAgree<float>(s, p, o, s.name);
    o.rgba8 = true;
    expectPathsAgree<float>(s, p, o, s.name + " rgba8");
    o.rgba8 = false;
    o.yDown = false;  // a framebuffer object's orientation
    expectPathsAgree<float>(s, p, o, s.name + " y-up");
  }
}

TEST(FastPath, OptionsAndPrecisionsMatchTheScalarPath) {
  const scene::Scene clipped = parse(kClippedScene);
  const scene::Scene large = parse(kLargeTriangles);
  for (const scene::Scene* s : {&clipped, &large}) {
    const scene::PreparedScene p = scene::prepare(*s);
    for (scene::Shade shade : {scene::Shade::Flat, scene::Shade::Smooth, scene::Shade::Phong}) {
      for (CullMode cull : {CullMode::None, CullMode::Back, CullMode::Front}) {
        RenderOptions o;
        o.shade = shade;
        o.cull = cull;
        const std::string what =
            "shade " + std::to_string(int(shade)) + " cull " + std::to_string(int(cull));
        expectPathsAgree<float>(*s, p, o, what);
        o.keepSurface = true;
        o.depthTest = false;
        o.rgba8 = true;
        expectPathsAgree<float>(*s, p, o, what + " surface, no depth test, rgba8");
      }
      RenderOptions o;
      o.shade = shade;
      expectPathsAgree<double>(*s, p, o, "double");
      expectPathsAgree<long double>(*s, p, o, "long double");
    }
  }
}

TEST(FastPath, SameBitsForAnyThreadCountAndEitherKernelBuild) {
  const scene::Scene clipped = parse(kClippedScene);
  const std::vector<scene::Scene> scenes = gallery();
  const auto watt = std::find_if(scenes.begin(), scenes.end(),
                                 [](const scene::Scene& s) { return s.name == "watt-kd-ks"; });
  ASSERT_NE(watt, scenes.end());
  for (const scene::Scene* s : {&clipped, &*watt}) {
    const scene::PreparedScene p = scene::prepare(*s, 300, 260);
    RenderOptions o;
    o.threads = 1;
    const RenderOutput<float> one = render<float>(*s, p, o);
    EXPECT_GT(one.fragments, 1000u);
    for (int threads : {2, 3, 5, 8}) {
      o.threads = threads;
      expectIdentical(one, render<float>(*s, p, o), std::to_string(threads) + " threads");
    }
    o.threads = 2;
    o.vectorKernels = false;  // the baseline build of the kernels
    expectIdentical(one, render<float>(*s, p, o), "baseline kernels");
    o.shade = scene::Shade::Phong;
    const RenderOutput<double> a = render<double>(*s, p, o);
    o.threads = 3;
    o.vectorKernels = true;
    expectIdentical(a, render<double>(*s, p, o), "double, threads and kernels");
  }
}

TEST(FastPath, CallerShadersMatchTheScalarPath) {
  const scene::Scene s = parse(kClippedScene);
  const scene::PreparedScene p = scene::prepare(s);
  // A shader that is not GL's equation: the normal as a colour, the back face darker.
  const ShaderFactory<float> shaders = [](std::size_t object) -> PointShader<float> {
    return [object](const glm::vec4& position, const glm::vec3& n, bool back) {
      ShadedColor<float> c;
      const float k = back ? 0.25f : 1.0f;
      c.primary = glm::vec4(k * (n.x * 0.5f + 0.5f), k * (n.y * 0.5f + 0.5f),
                            float(object) * 0.2f + position.z * 0.01f, 1.0f);
      c.secondary = glm::vec4(0.1f, 0.0f, k * 0.2f, 1.0f);
      return c;
    };
  };
  for (scene::Shade shade : {scene::Shade::Flat, scene::Shade::Smooth, scene::Shade::Phong}) {
    RenderOptions o;
    o.shade = shade;
    o.path = RenderPath::Scalar;
    const RenderOutput<float> scalar = renderWith<float>(s, p, o, shaders);
    o.path = RenderPath::Fast;
    expectIdentical(scalar, renderWith<float>(s, p, o, shaders), "caller's shader");
  }
}

TEST(FastPath, RenderIntoReusesItsBuffersAndDrawsTheSame) {
  const scene::Scene s = parse(kClippedScene);
  const scene::PreparedScene p = scene::prepare(s);
  const scene::PreparedScene small = scene::prepare(s, 64, 48);
  const RenderOutput<float> fresh = render<float>(s, p);
  RenderOutput<float> out;
  renderInto<float>(s, p, {}, out);
  const float* image = out.color.pixels.data();
  renderInto<float>(s, p, {}, out);  // same size: the same buffers
  EXPECT_EQ(out.color.pixels.data(), image);
  expectIdentical(fresh, out, "second frame");
  renderInto<float>(s, small, {}, out);  // another size, then back
  expectIdentical(render<float>(s, small), out, "smaller frame");
  renderInto<float>(s, p, {}, out);
  expectIdentical(fresh, out, "back to the first size");
  const RenderOutput<float> copy = out;  // a copy draws too (without the scratch)
  EXPECT_EQ(copy.scratch.state, nullptr);
}

TEST(FastPath, BuffersCanBeLeftOut) {
  const scene::Scene s = parse(kClippedScene);
  const scene::PreparedScene p = scene::prepare(s);
  RenderOptions all;
  all.keepSurface = true;
  RenderOptions few = all;
  few.buffers = RenderBuffers::imageAndCoverage();
  for (RenderPath path : {RenderPath::Fast, RenderPath::Scalar}) {
    all.path = few.path = path;
    const RenderOutput<float> a = render<float>(s, p, all);
    const RenderOutput<float> b = render<float>(s, p, few);
    EXPECT_EQ(a.color.pixels, b.color.pixels);
    EXPECT_EQ(a.object, b.object);
    EXPECT_EQ(a.fragments, b.fragments);
    EXPECT_FALSE(a.colorT.empty());
    EXPECT_FALSE(a.eyeNormal.empty());
    EXPECT_TRUE(b.colorT.empty());
    EXPECT_TRUE(b.triangle.empty());
    EXPECT_TRUE(b.frontFacing.empty());
    EXPECT_TRUE(b.depth.empty());
    EXPECT_TRUE(b.eyePosition.empty());
    EXPECT_TRUE(b.eyeNormal.empty());
  }
}

// --- The batch lighting over random setups (as reference_random_test.cpp draws them).

using test_support::Random;

LightingSetup<float> randomBatchSetup(Random& r) {
  LightingSetup<float> s;
  s.key.localViewer = r.chance(0.5);
  s.key.twoSide = r.chance(0.5);
  s.key.separateSpecular = r.chance(0.5);
  const int n = r.integer(0, scene::kMaxLights);
  for (int i = 0; i < n; ++i) {
    LightEye<float> l;
    const bool positional = r.chance(0.6);
    l.position = positional ? glm::vec4(r.uniform(-10, 10), r.uniform(-10, 10), r.uniform(-10, 10),
                                        r.chance(0.2) ? 2.0f : 1.0f)
                            : glm::vec4(r.unit() * r.uniform(0.5f, 3.0f), 0.0f);
    l.ambient = r.color();
    l.diffuse = r.color();
    l.specular = r.chance(0.2) ? glm::vec4(0, 0, 0, 1) : r.color();
    if (r.chance(0.4)) {
      l.spotCutoff = r.uniform(1.0f, 90.0f);
      l.spotExponent = r.chance(0.2) ? 0.0f : r.uniform(0.0f, 128.0f);
      l.spotDirection = r.unit() * r.uniform(0.5f, 2.0f);
    }
    l.spotCosCutoff = spotCosCutoff<float>(l.spotCutoff);
    if (positional && r.chance(0.6))
      l.attenuation = glm::vec3(r.uniform(0.05f, 2.0f), r.uniform(0.0f, 1.0f), r.uniform(0, 0.5f));
    s.lights.push_back(l);
  }
  auto material = [&] {
    MaterialT<float> m;
    m.ambient = r.color();
    m.diffuse = r.color();
    m.specular = r.chance(0.2) ? glm::vec4(0, 0, 0, 1) : r.color();
    m.emission = r.color() * 0.3f;
    m.shininess = r.chance(0.2) ? 0.0f : r.uniform(0.0f, 128.0f);
    return m;
  };
  s.front = material();
  s.back = r.chance(0.5) ? s.front : material();
  s.sceneAmbient = r.color();
  refreshKey(s);
  return s;
}

TEST(BatchLighting, IsLightingShadeBitForBitOverRandomSetups) {
  Random r(20240613u);
  constexpr int kSetups = 3000;
  constexpr std::size_t kPoints = 37;  // not a multiple of 8: the last lanes are partial
  std::size_t channels = 0;
  for (int k = 0; k < kSetups; ++k) {
    const LightingSetup<float> setup = randomBatchSetup(r);
    const Lighting<float> lighting(setup);
    std::vector<float> px(kPoints), py(kPoints), pz(kPoints), pw(kPoints), nx(kPoints), ny(kPoints),
        nz(kPoints);
    for (std::size_t i = 0; i < kPoints; ++i) {
      const float w = r.chance(0.1) ? r.uniform(0.5f, 2.0f) : 1.0f;  // w != 1 now and then
      px[i] = r.uniform(-5, 5) * w;
      py[i] = r.uniform(-5, 5) * w;
      pz[i] = r.uniform(-15, -1) * w;
      pw[i] = w;
      const glm::vec3 n = r.unit() * (r.chance(0.1) ? r.uniform(0.5f, 1.5f) : 1.0f);
      nx[i] = n.x;
      ny[i] = n.y;
      nz[i] = n.z;
    }
    for (bool vectorize : {true, false}) {
      const BatchLighting batch(lighting, vectorize);
      for (bool back : {false, true}) {
        std::vector<float> out(kPoints * 8, -7.0f);
        batch.shade(px.data(), py.data(), pz.data(), pw.data(), nx.data(), ny.data(), nz.data(),
                    kPoints, back, out.data(), 8);
        for (std::size_t i = 0; i < kPoints; ++i) {
          const LitColor<float> want = lighting.shade(glm::vec4(px[i], py[i], pz[i], pw[i]),
                                                      glm::vec3(nx[i], ny[i], nz[i]), back);
          for (int c = 0; c < 4; ++c) {
            ASSERT_EQ(std::memcmp(&out[i * 8 + std::size_t(c)], &want.primary[c], 4), 0)
                << "setup " << k << " point " << i << " primary " << c << ": "
                << out[i * 8 + std::size_t(c)] << " vs " << want.primary[c];
            ++channels;
            if (setup.key.separateSpecular) {
              ASSERT_EQ(std::memcmp(&out[i * 8 + 4 + std::size_t(c)], &want.secondary[c], 4), 0)
                  << "setup " << k << " point " << i << " secondary " << c;
              ++channels;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(channels, std::size_t(kSetups) * kPoints * 16);
}

}  // namespace
}  // namespace lightlab::reference
