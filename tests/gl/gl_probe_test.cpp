// The equation probe: one GL_POINT per pixel with that pixel's eye-space position and normal,
// lit by genuine GL (its own equation per pixel, no rasterization of triangles), read back at
// the pixel it landed on; every landing verified by a colour-id pass.
#include "compare/policy.h"
#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "gl/levels.h"
#include "reference/bound.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"
#include "reference/renderer.h"
#include "reference/transform.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

std::string processDriver() {
  const char* name = std::getenv("GALLIUM_DRIVER");
  return name && *name ? name : "llvmpipe";
}

std::unique_ptr<Backend> makeBackend(int width, int height,
                                     PixelFormat format = PixelFormat::RGBA32F) {
  BackendOptions options;
  options.driver = processDriver();
  options.width = width;
  options.height = height;
  options.format = format;
  BackendResult made = createBackend(options);
  EXPECT_TRUE(made.backend) << made.error;
  return std::move(made.backend);
}

std::vector<scene::Scene> gallery() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(LIGHTLAB_SOURCE_DIR) + "/app/scenes"))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<scene::Scene> scenes;
  for (const auto& file : files) {
    scene::LoadResult loaded = scene::loadScene(file.string());
    EXPECT_TRUE(loaded.ok()) << file;
    if (loaded.ok() && scene::glRefusals(*loaded.scene).empty()) scenes.push_back(*loaded.scene);
  }
  return scenes;
}

struct Probes {
  std::vector<std::uint32_t> objects;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::ivec2> pixels;
  std::vector<std::uint8_t> back;
  void add(std::uint32_t object, glm::vec3 p, glm::vec3 n, glm::ivec2 pixel, bool b = false) {
    objects.push_back(object);
    positions.push_back(p);
    normals.push_back(n);
    pixels.push_back(pixel);
    back.push_back(b ? 1 : 0);
  }
  ProbeResult run(Backend& backend, const scene::Scene& s, const scene::PreparedScene& p) const {
    return probePoints(backend, s, p, objects, positions, normals, pixels, back);
  }
};

// Ortho [-4, 4]² on 32×32 pixels (4 pixels per unit), the viewer at z = 5: pixel (x, y) (row 0
// at the top) has its centre at eye (-4 + (x + 0.5)/4, 4 - (y + 0.5)/4), exact in float.
scene::Scene orthoScene() {
  scene::Scene s;
  s.image.width = s.image.height = 32;
  s.camera.projection = scene::Projection::Ortho;
  s.camera.ortho = {-4.0f, 4.0f, -4.0f, 4.0f};
  s.lights = {scene::defaultLight(0)};
  scene::Object plane;
  plane.mesh.kind = scene::MeshKind::Plane;
  s.objects = {plane};
  return s;
}
glm::vec3 centreOf(int x, int y) {
  return {-4.0f + (float(x) + 0.5f) / 4.0f, 4.0f - (float(y) + 0.5f) / 4.0f, -5.0f};
}

// Every pixel of the image probed at its centre, normal towards the viewer: all land on their
// own pixel, with the head-on colour 0.8 + 0.2·0.2 (§2.14.1; ten roundings: γ(10) < 1e-6).
TEST(GlProbe, EveryPixelCentreLandsOnItsPixel) {
  for (PixelFormat format : {PixelFormat::RGBA32F, PixelFormat::RGBA8}) {
    const scene::Scene s = orthoScene();
    const scene::PreparedScene prepared = scene::prepare(s);
    auto backend = makeBackend(32, 32, format);
    ASSERT_TRUE(backend);
    Probes probes;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) probes.add(0, centreOf(x, y), {0.0f, 0.0f, 1.0f}, {x, y});
    const ProbeResult result = probes.run(*backend, s, prepared);
    ASSERT_TRUE(result.ok()) << result.error;
    EXPECT_EQ(result.misses, 0u);
    for (std::size_t i = 0; i < probes.pixels.size(); ++i) {
      ASSERT_EQ(result.landedAt[i], probes.pixels[i]) << "probe " << i;
      if (format == PixelFormat::RGBA32F)
        EXPECT_NEAR(result.colors[i].r, 0.84, 1e-6);
      else
        EXPECT_EQ(result.colors[i].r, 214.0f / 255.0f);  // round(0.84·255 = 214.2)
    }
    // Both passes are in the trace; the lit pass draws once per (object, facing) group.
    EXPECT_EQ(result.trace.count("glDrawArrays"), 2u);
    EXPECT_EQ(result.trace.count("glColorPointer"), 1u);
  }
}

// A miss is detected and located: a probe aimed at the wrong pixel lands where it projects; of
// two probes on one pixel, the first is drawn over (nowhere).
TEST(GlProbe, MissesAreCountedAndLocated) {
  const scene::Scene s = orthoScene();
  const scene::PreparedScene prepared = scene::prepare(s);
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  Probes probes;
  probes.add(0, centreOf(3, 4), {0.0f, 0.0f, 1.0f}, {3, 4});      // lands
  probes.add(0, centreOf(10, 20), {0.0f, 0.0f, 1.0f}, {11, 20});  // aimed wrong
  probes.add(0, centreOf(7, 7), {0.0f, 0.0f, 1.0f}, {7, 7});      // drawn over by the next
  probes.add(0, centreOf(7, 7), {0.0f, 0.0f, 1.0f}, {7, 7});
  probes.add(0, {-9.0f, 0.0f, -5.0f}, {0.0f, 0.0f, 1.0f}, {0, 16});  // outside the view
  const ProbeResult result = probes.run(*backend, s, prepared);
  ASSERT_TRUE(result.ok()) << result.error;
  EXPECT_EQ(result.misses, 3u);
  EXPECT_EQ(result.landed, (std::vector<std::uint8_t>{1, 0, 0, 1, 0}));
  EXPECT_EQ(result.landedAt[1], glm::ivec2(10, 20));
  EXPECT_EQ(result.landedAt[2], glm::ivec2(-1, -1));
  EXPECT_EQ(result.landedAt[4], glm::ivec2(-1, -1));
  // The lit image holds the background where no probe was drawn.
  EXPECT_EQ(result.image.at(20, 20)[0], s.image.background.r);
  EXPECT_GT(result.image.at(3, 4)[0], 0.5f);
  // Bad input is refused before any GL call.
  Probes bad = probes;
  bad.pixels[0] = {32, 0};
  EXPECT_NE(bad.run(*backend, s, prepared).error.find("outside the 32x32 buffer"),
            std::string::npos);
  bad = probes;
  bad.objects[0] = 5;
  EXPECT_NE(bad.run(*backend, s, prepared).error.find("names object 5"), std::string::npos);
}

// Per-object lighting state: the same point and normal under two objects' materials and light
// subsets gives each object's own colour; a back-facing probe of a two-sided scene gives the back
// colour (back material, −n), which a point (always front) cannot give by itself.
TEST(GlProbe, EachProbeHasItsObjectsLightingAndFacing) {
  scene::Scene s = orthoScene();
  s.model.twoSide = true;
  scene::Light red = scene::defaultLight(1);
  red.diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
  red.position = {0.0f, 0.0f, 1.0f, 0.0f};
  s.lights = {scene::defaultLight(0), red};
  scene::Object a = s.objects[0], b = a;
  a.lights = std::vector<int>{0};
  a.front.diffuse = {0.5f, 0.5f, 0.5f, 1.0f};
  a.back = scene::Material{};
  a.back->emission = {0.0f, 0.0f, 0.1f, 1.0f};
  b.lights = std::vector<int>{1};
  b.front.diffuse = {0.25f, 0.75f, 1.0f, 1.0f};
  s.objects = {a, b};
  const scene::PreparedScene prepared = scene::prepare(s);
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  const glm::vec3 n(0.0f, 0.0f, 1.0f);
  Probes probes;
  probes.add(0, centreOf(5, 5), n, {5, 5});
  probes.add(1, centreOf(6, 5), n, {6, 5});
  probes.add(0, centreOf(7, 5), n, {7, 5});
  probes.add(0, centreOf(8, 5), -n, {8, 5}, true);  // a back face whose normal points away
  const ProbeResult result = probes.run(*backend, s, prepared);
  ASSERT_TRUE(result.ok()) << result.error;
  EXPECT_EQ(result.misses, 0u);
  for (std::size_t i = 0; i < probes.pixels.size(); ++i) {
    const reference::LightingSetup<float> setup =
        reference::makeSetup<float>(s, prepared, probes.objects[i]);
    const glm::vec4 expected =
        reference::Lighting<float>(setup)
            .shade(glm::vec4(probes.positions[i], 1.0f), probes.normals[i], probes.back[i] != 0)
            .primary;
    // Ten float roundings of values ≤ 1: γ(10) < 1e-6 (the float reference and GL may round
    // differently, the equation is the same).
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(result.colors[i][c], expected[c], 1e-6) << "probe " << i << " channel " << c;
  }
  EXPECT_NEAR(result.colors[0].r, 0.5 + 0.04, 1e-6);        // light 0 on a's grey
  EXPECT_NEAR(result.colors[1].g, 0.04, 1e-6);              // light 1 is red: no green diffuse
  EXPECT_NEAR(result.colors[1].r, 0.25 + 0.04, 1e-6);       // b's diffuse red under the red light
  EXPECT_NEAR(result.colors[3].b, 0.8 + 0.04 + 0.1, 1e-6);  // back: default diffuse + emission
  EXPECT_NEAR(result.colors[2].b, 0.5 + 0.04, 1e-6);        // front: a's grey, no emission
  // One draw per (object, facing) group in the lit pass, and one for the id pass.
  EXPECT_EQ(result.trace.count("glDrawArrays"), 4u);
}

// probePointsInChunks gives probePoints' colours and landings, bit for bit, whatever the chunk
// size: probes of two objects and both facings, in probePoints' draw order (by object and
// facing), with strays that land on another probe's pixel drawn before or after it — in
// another chunk as soon as chunks are small — a probe drawn over, and one outside the view.
TEST(GlProbe, ChunksGiveOneCallsColoursAndLandings) {
  scene::Scene s = orthoScene();
  s.model.twoSide = true;
  scene::Object a = s.objects[0], b = a;
  a.front.diffuse = {0.5f, 0.25f, 0.125f, 1.0f};
  a.back = scene::Material{};
  a.back->emission = {0.0f, 0.0f, 0.1f, 1.0f};
  b.front.diffuse = {0.25f, 0.75f, 1.0f, 1.0f};
  s.objects = {a, b};
  const scene::PreparedScene prepared = scene::prepare(s);
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  const glm::vec3 n(0.0f, 0.6f, 0.8f);
  Probes probes;
  for (int y = 0; y < 32; y += 3)  // object 0, front
    for (int x = 0; x < 32; x += 2) probes.add(0, centreOf(x, y), n, {x, y});
  probes.add(0, centreOf(4, 3), n, {5, 3});         // stray: on (4, 3), drawn after its probe
  probes.add(0, {-9.0f, 0.0f, -5.0f}, n, {1, 1});   // outside the view
  probes.add(0, centreOf(1, 1), -n, {1, 1}, true);  // object 0, back
  probes.add(0, centreOf(3, 1), -n, {3, 1}, true);
  probes.add(0, centreOf(3, 1), -n, {3, 1}, true);  // draws over the previous one
  probes.add(1, centreOf(6, 6), n, {7, 6});         // object 1, stray on (6, 6) of object 0
  for (int x = 1; x < 32; x += 2) probes.add(1, centreOf(x, 7), n, {x, 7});
  probes.add(1, centreOf(9, 7), n, {9, 8});  // stray: on (9, 7), drawn after its probe
  const ProbeResult whole = probes.run(*backend, s, prepared);
  ASSERT_TRUE(whole.ok()) << whole.error;
  ASSERT_GE(whole.misses, 5u);  // the strays, the probe outside, the one drawn over …
  const std::size_t total = probes.pixels.size();
  for (std::size_t size :
       {std::size_t(1), std::size_t(2), std::size_t(5), std::size_t(64), total}) {
    const std::size_t chunks = (total + size - 1) / size;
    std::vector<glm::vec4> colors;
    std::vector<std::uint8_t> landed;
    std::size_t reads = 0, written = 0;
    const ChunkedProbeResult r = probePointsInChunks(
        *backend, s, prepared, chunks,
        [&](std::size_t k, ProbeChunk& c) {
          ++reads;
          const std::size_t first = k * size, last = std::min(total, first + size);
          auto part = [&](const auto& v) {
            return std::vector(v.begin() + std::ptrdiff_t(first), v.begin() + std::ptrdiff_t(last));
          };
          c = {part(probes.objects), part(probes.positions), part(probes.normals),
               part(probes.pixels), part(probes.back)};
          return std::string();
        },
        [&](std::size_t k, const ProbeChunk& c, const std::vector<glm::vec4>& cc,
            const std::vector<std::uint8_t>& cl) {
          EXPECT_EQ(k, written++);
          EXPECT_EQ(cc.size(), c.size());
          colors.insert(colors.end(), cc.begin(), cc.end());
          landed.insert(landed.end(), cl.begin(), cl.end());
          return std::string();
        });
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(reads, 4 * chunks);
    EXPECT_EQ(r.probes, total);
    EXPECT_EQ(r.misses, whole.misses) << size << " a chunk";
    EXPECT_EQ(landed, whole.landed) << size << " a chunk";
    ASSERT_EQ(colors.size(), total);
    // Bit for bit: the same GL arithmetic on the same inputs, read where the same probe is.
    EXPECT_EQ(std::memcmp(colors.data(), whole.colors.data(), total * sizeof(glm::vec4)), 0)
        << size << " a chunk";
  }
  // The pixels read one by one are the whole buffer's there, float and 8-bit, through OSMesa's
  // own buffer and through the default (a whole-buffer read).
  std::vector<float> all(32 * 32 * 4);
  std::vector<unsigned char> all8(all.size());
  ASSERT_EQ(backend->readPixels(all.data()), "");
  ASSERT_EQ(backend->readPixels8(all8.data()), "");
  const std::vector<int> xy = {0, 0, 31, 0, 4, 3, 9, 7, 0, 31, 31, 31};
  std::vector<float> at(24), atBase(24);
  std::vector<unsigned char> at8(24), at8Base(24);
  ASSERT_EQ(backend->readPixelsAt(xy.data(), 6, at.data()), "");
  ASSERT_EQ(backend->Backend::readPixelsAt(xy.data(), 6, atBase.data()), "");
  ASSERT_EQ(backend->readPixels8At(xy.data(), 6, at8.data()), "");
  ASSERT_EQ(backend->Backend::readPixels8At(xy.data(), 6, at8Base.data()), "");
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t c = 0; c < 4; ++c) {
      const std::size_t k = (std::size_t(xy[2 * i + 1]) * 32 + std::size_t(xy[2 * i])) * 4 + c;
      EXPECT_EQ(std::memcmp(&at[4 * i + c], &all[k], sizeof(float)), 0) << i;
      EXPECT_EQ(std::memcmp(&atBase[4 * i + c], &all[k], sizeof(float)), 0) << i;
      EXPECT_EQ(at8[4 * i + c], all8[k]) << i;
      EXPECT_EQ(at8Base[4 * i + c], all8[k]) << i;
    }
  EXPECT_NE(all[(7 * 32 + 9) * 4], all[(0 * 32 + 1) * 4]);  // a probe, not the background

  // What one chunk refuses names the probe by its index among all.
  Probes bad = probes;
  bad.objects[40] = 5;
  const ChunkedProbeResult refused = probePointsInChunks(
      *backend, s, prepared, 2,
      [&](std::size_t k, ProbeChunk& c) {
        const std::size_t first = k * 32, last = k == 0 ? 32 : total;
        auto part = [&](const auto& v) {
          return std::vector(v.begin() + std::ptrdiff_t(first), v.begin() + std::ptrdiff_t(last));
        };
        c = {part(bad.objects), part(bad.positions), part(bad.normals), part(bad.pixels),
             part(bad.back)};
        return std::string();
      },
      [](std::size_t, const ProbeChunk&, const std::vector<glm::vec4>&,
         const std::vector<std::uint8_t>&) { return std::string(); });
  EXPECT_NE(refused.error.find("probe 40 names object 5"), std::string::npos) << refused.error;
}

// The levels share the context's state with the Driver: after feedback and probes (lighting off,
// depth test off, a colour array on), a frame drawn in the same context is the fresh context's.
TEST(GlProbe, AContextAfterTheLevelsDrawsAsAFreshOne) {
  const std::vector<scene::Scene> scenes = gallery();
  auto it = std::find_if(scenes.begin(), scenes.end(),
                         [](const scene::Scene& s) { return s.name == "two-sided"; });
  ASSERT_NE(it, scenes.end());
  const scene::PreparedScene prepared = scene::prepare(*it);
  auto used = makeBackend(prepared.width, prepared.height);
  auto fresh = makeBackend(prepared.width, prepared.height);
  ASSERT_TRUE(used && fresh);
  if (processDriver() != "softpipe") {  // feedback is refused there
    ASSERT_TRUE(feedbackVertexColors(*used, *it, prepared).ok());
  }
  Probes probes;
  probes.add(0, {0.1f, 0.2f, -4.0f}, {0.0f, 0.6f, 0.8f}, {prepared.width / 2, prepared.height / 2},
             true);
  const ProbeResult probed = probes.run(*used, *it, prepared);
  ASSERT_TRUE(probed.ok()) << probed.error;
  const DrawResult again = Driver(*used).draw(*it, prepared);
  const DrawResult first = Driver(*fresh).draw(*it, prepared);
  ASSERT_TRUE(again.ok() && first.ok()) << again.error << first.error;
  EXPECT_FALSE(again.trace.fromDefaultState);
  std::vector<float> a(std::size_t(prepared.width) * prepared.height * 4), b(a.size());
  used->readPixels(a.data());
  fresh->readPixels(b.data());
  EXPECT_EQ(a, b) << again.trace.listing();
}

// The whole gallery, one probe per covered pixel at the reference's interpolated eye position
// and normal (reference::render keepSurface, in the orientation of the backend's buffer):
// every probe must land on its own pixel, and GL's colour must be the specification's within
// GL's accuracy (compare::probeTolerance), the truth being the equation in long double at the
// same float inputs; unstable pixels (a discontinuity within the truth's bound) are counted.
TEST(GlProbe, GalleryProbesLandAndAgreeWithTheSpecification) {
  using LD = long double;
  using B = reference::Bound<LD, reference::FloatRounding>;
  const std::vector<scene::Scene> scenes = gallery();
  ASSERT_GE(scenes.size(), 20u);
  std::size_t allProbes = 0, allMisses = 0, allFailures = 0;
  for (const scene::Scene& s : scenes) {
    const scene::PreparedScene prepared = scene::prepare(s);
    auto backend = makeBackend(prepared.width, prepared.height);
    ASSERT_TRUE(backend);
    reference::RenderOptions options;
    options.yDown = backend->yDown();
    options.keepSurface = true;
    const reference::RenderOutput<float> surface = reference::render<float>(s, prepared, options);
    ASSERT_TRUE(surface.error.empty()) << s.name << ": " << surface.error;
    Probes probes;
    for (int y = 0; y < prepared.height; ++y)
      for (int x = 0; x < prepared.width; ++x) {
        const std::size_t i = surface.index(x, y);
        if (!surface.covered(x, y)) continue;
        const bool back = s.model.twoSide && !surface.frontFacing[i];
        probes.add(std::uint32_t(surface.object[i]), surface.eyePosition[i], surface.eyeNormal[i],
                   {x, y}, back);
      }
    const auto start = std::chrono::steady_clock::now();
    const ProbeResult result = probes.run(*backend, s, prepared);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(result.ok()) << s.name << ": " << result.error;

    const double threshold = compare::probeTolerance(compare::profileOf(s)).threshold();
    const bool normalize = s.render.normalize == scene::NormalMode::Normalize;
    std::vector<reference::Lighting<float>> lightF;
    std::vector<reference::Lighting<LD>> lightL;
    std::vector<reference::Lighting<B>> lightB;
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      const auto setupF = reference::makeSetup<float>(s, prepared, k);
      const auto setupL = reference::makeSetup<LD>(s, prepared, k);
      lightF.emplace_back(setupF);
      lightL.emplace_back(setupL);
      lightB.emplace_back(reference::boundSetup<reference::FloatRounding>(setupL, setupF));
    }
    std::size_t unstable = 0, exactFloat = 0, failures = 0, missReports = 0;
    double maxTruth = 0.0;
    for (std::size_t i = 0; i < probes.pixels.size(); ++i) {
      if (!result.landed[i]) {
        if (++missReports <= 3)
          ADD_FAILURE() << s.name << ": probe for pixel (" << probes.pixels[i].x << ", "
                        << probes.pixels[i].y << ") landed at (" << result.landedAt[i].x << ", "
                        << result.landedAt[i].y << ")";
        continue;
      }
      const std::size_t k = probes.objects[i];
      const bool back = probes.back[i] != 0;
      // GL_NORMALIZE normalizes the given normal (GL's order: dot, 1/sqrt, multiply); else GL
      // uses it as given (rescale's factor is 1 under the identity modelview).
      const glm::vec3 given = probes.normals[i];
      const glm::vec3 nF = normalize ? reference::normalizeVector(given) : given;
      const glm::vec<3, LD> givenL(given);
      const glm::vec<3, LD> nL = normalize ? reference::normalizeVector(givenL) : givenL;
      const glm::vec4 pF(probes.positions[i], 1.0f);
      const glm::vec<4, LD> pL(pF);
      // The pixel is the colour sum (§3.9): primary + secondary RGB (the secondary is zero
      // without separate specular), not clamped in a float buffer; alpha the primary's.
      const auto litF = lightF[k].shade(pF, nF, back);
      const auto litL = lightL[k].shade(pL, nL, back);
      const glm::vec4 colourF(glm::vec3(litF.primary) + glm::vec3(litF.secondary), litF.primary.a);
      const glm::vec<4, LD> colourL(glm::vec<3, LD>(litL.primary) + glm::vec<3, LD>(litL.secondary),
                                    litL.primary.a);
      const glm::vec<4, B> pB(B(pF.x), B(pF.y), B(pF.z), B(pF.w));
      const glm::vec<3, B> nB(B(nF.x), B(nF.y), B(nF.z));
      const auto bound = lightB[k].shade(pB, nB, back);
      const glm::vec4 gl = result.colors[i];
      exactFloat += gl == colourF ? 1 : 0;
      bool isUnstable = false;
      for (int c = 0; c < 4; ++c)
        isUnstable = isUnstable || bound.primary[c].unstable || bound.secondary[c].unstable;
      if (isUnstable) {
        ++unstable;
        continue;
      }
      for (int c = 0; c < 4; ++c) {
        const double e = std::abs(double(LD(gl[c]) - colourL[c]));
        maxTruth = std::max(maxTruth, e);
        if (e > threshold && ++failures <= 3)
          ADD_FAILURE() << s.name << " pixel (" << probes.pixels[i].x << ", " << probes.pixels[i].y
                        << ") channel " << c << ": GL " << gl[c] << ", truth " << double(colourL[c])
                        << ", threshold " << threshold;
      }
    }
    std::printf(
        "[ measured ] %s %-22s %7zu probes, %zu misses, %zu unstable: max |GL - truth| "
        "%.3g (threshold %.3g), %5.1f%% bit-exact with the float reference, %.0f ms\n",
        processDriver().c_str(), s.name.c_str(), probes.pixels.size(), result.misses, unstable,
        maxTruth, threshold,
        probes.pixels.empty() ? 0.0 : 100.0 * double(exactFloat) / double(probes.pixels.size()),
        ms);
    allProbes += probes.pixels.size();
    allMisses += result.misses;
    allFailures += failures;
  }
  EXPECT_EQ(allMisses, 0u);
  EXPECT_EQ(allFailures, 0u);
  EXPECT_GT(allProbes, 100000u);
}

}  // namespace
}  // namespace lightlab::gl
