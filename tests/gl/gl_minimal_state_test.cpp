// The Driver issues only the state that differs from what GL holds (GL's initial state,
// Table 2.10 of the GL 2.1 specification, in a fresh context), and reports GL errors by call.
#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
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

std::vector<float> pixels(const Backend& backend) {
  std::vector<float> rgba(std::size_t(backend.width()) * backend.height() * 4);
  backend.readPixels(rgba.data());
  return rgba;
}

// The enum names a call passes, in order ("GL_LIGHT0", "GL_DIFFUSE").
std::vector<std::string> enumArgs(const Call& call) {
  std::vector<std::string> names;
  for (const Arg& arg : call.args)
    if (const auto* e = std::get_if<EnumArg>(&arg)) names.push_back(e->name);
  return names;
}

bool passes(const Call& call, const std::string& name) {
  for (const std::string& n : enumArgs(call))
    if (n == name) return true;
  return false;
}

std::size_t countPassing(const CallTrace& trace, const std::string& prefix) {
  std::size_t n = 0;
  for (const Call& call : trace.calls)
    for (const std::string& e : enumArgs(call)) n += e.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

std::vector<std::string> callNames(const CallTrace& trace) {
  std::vector<std::string> names;
  for (const Call& call : trace.calls) names.push_back(call.name);
  return names;
}

// A sphere under light 0 with every parameter at GL's default.
scene::Scene defaultScene() {
  scene::Scene s;
  s.image.width = s.image.height = 32;
  s.lights = {scene::defaultLight(0)};
  scene::Object sphere;
  sphere.mesh.slices = 16;
  sphere.mesh.stacks = 8;
  s.objects = {sphere};
  return s;
}

DrawResult drawOn(Backend& backend, const scene::Scene& s) {
  return Driver(backend).draw(s, scene::prepare(s));
}

TEST(GlMinimalState, DefaultSceneIssuesOnlyFrameAndGeometry) {
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  const DrawResult drawn = drawOn(*backend, defaultScene());
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  // No glMaterial*, no glLight* (light 0's defaults, its default position (0,0,1,0) in eye
  // space), no glLightModel*, no glShadeModel, no glViewport (the initial viewport is the
  // buffer), and clear colour (0,0,0,1) differs from GL's (0,0,0,0).
  const std::vector<std::string> expected = {
      "glDisable", "glClearColor", "glClear", "glEnable", "glEnable", "glMatrixMode",
      "glLoadMatrixf", "glMatrixMode", "glEnable", "glLoadMatrixf", "glEnableClientState",
      "glEnableClientState",
      // the sphere into three buffer objects, once
      "glGenBuffers", "glGenBuffers", "glGenBuffers", "glBindBuffer", "glBufferData",
      "glBindBuffer", "glBufferData", "glBindBuffer", "glBufferData", "glVertexPointer",
      "glBindBuffer", "glNormalPointer", "glDrawElements", "glFinish"};
  EXPECT_EQ(callNames(drawn.trace), expected) << drawn.trace.listing();
  EXPECT_EQ(drawn.trace.calls[0].text(), "glDisable(GL_DITHER)");
  EXPECT_EQ(drawn.trace.calls[8].text(), "glEnable(GL_LIGHT0)");
  // and the sphere is drawn: its lit centre is brighter than the model ambient alone
  const std::vector<float> rgba = pixels(*backend);
  EXPECT_GT(rgba[(16 * 32 + 16) * 4], 0.5f);
}

TEST(GlMinimalState, DefaultMaterialsIssueNoMaterialCalls) {
  scene::Scene s = defaultScene();
  s.objects.push_back(s.objects[0]);
  s.objects[1].translate = {1.0f, 0.0f, 0.0f};
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  DrawResult drawn = drawOn(*backend, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  EXPECT_EQ(drawn.trace.count("glMaterialfv"), 0u);
  EXPECT_EQ(drawn.trace.count("glMaterialf"), 0u);

  // The test can fail: one non-default parameter is one call, for both faces.
  s.objects[1].front.specular = {0.5f, 0.5f, 0.5f, 1.0f};
  auto other = makeBackend(32, 32);
  ASSERT_TRUE(other);
  drawn = drawOn(*other, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  ASSERT_EQ(drawn.trace.count("glMaterialfv"), 1u) << drawn.trace.listing();
  EXPECT_EQ(drawn.trace.count("glMaterialf"), 0u);
  for (const Call& call : drawn.trace.calls) {
    if (call.name == "glMaterialfv") {
      EXPECT_EQ(call.text(), "glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, {0.5, 0.5, 0.5, 1})");
    }
  }
}

TEST(GlMinimalState, NoSpotIssuesNoSpotCalls) {
  scene::Scene s = defaultScene();
  scene::Light positional = scene::defaultLight(1);
  positional.position = {2.0f, 2.0f, 2.0f, 1.0f};
  positional.diffuse = {0.5f, 0.5f, 0.5f, 1.0f};
  positional.spotDirection = {1.0f, 0.0f, 0.0f};  // no effect without a cutoff: not issued
  positional.spotExponent = 10.0f;
  scene::Light directional = scene::defaultLight(2);
  directional.position = {0.0f, 1.0f, 0.0f, 0.0f};
  directional.attenuation = {2.0f, 0.0f, 0.0f};  // no effect on a directional light (§2.14.1)
  s.lights = {scene::defaultLight(0), positional, directional};
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  DrawResult drawn = drawOn(*backend, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  EXPECT_EQ(countPassing(drawn.trace, "GL_SPOT_"), 0u) << drawn.trace.listing();
  EXPECT_EQ(countPassing(drawn.trace, "GL_CONSTANT_ATTENUATION"), 0u) << drawn.trace.listing();

  // A spot issues its cutoff, direction and exponent, for that light only.
  s.lights[1].spotCutoff = 40.0f;
  auto other = makeBackend(32, 32);
  ASSERT_TRUE(other);
  drawn = drawOn(*other, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  EXPECT_EQ(countPassing(drawn.trace, "GL_SPOT_"), 3u) << drawn.trace.listing();
  for (const Call& call : drawn.trace.calls) {
    if (passes(call, "GL_SPOT_CUTOFF")) {
      EXPECT_EQ(call.text(), "glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, 40)");
    }
  }
}

TEST(GlMinimalState, DefaultLightColoursIssueNothing) {
  scene::Scene s = defaultScene();
  scene::Light second = scene::defaultLight(1);  // black diffuse and specular: GL's default
  second.position = {0.0f, 0.0f, 1.0f, 0.0f};
  second.diffuse = {0.25f, 0.5f, 0.75f, 1.0f};  // the only non-default colour
  s.lights = {scene::defaultLight(0), second};
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  DrawResult drawn = drawOn(*backend, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  std::vector<std::string> lightCalls;
  for (const Call& call : drawn.trace.calls)
    if (call.name.rfind("glLight", 0) == 0 && call.name.rfind("glLightModel", 0) != 0)
      lightCalls.push_back(call.text());
  EXPECT_EQ(lightCalls,
            std::vector<std::string>{"glLightfv(GL_LIGHT1, GL_DIFFUSE, {0.25, 0.5, 0.75, 1})"});
  // The light model at its defaults issues nothing either.
  EXPECT_EQ(drawn.trace.count("glLightModelfv") + drawn.trace.count("glLightModeli"), 0u);
}

// Two-sided lighting with a back material sets the faces apart; without two-sided lighting
// the back material is unused (§2.14.1) and not issued.
TEST(GlMinimalState, BackMaterialOnlyWhenTwoSided) {
  scene::Scene s = defaultScene();
  s.objects[0].front.diffuse = {0.9f, 0.1f, 0.1f, 1.0f};
  s.objects[0].back = s.objects[0].front;
  s.objects[0].back->diffuse = {0.1f, 0.9f, 0.1f, 1.0f};
  s.objects[0].back->emission = {0.1f, 0.1f, 0.1f, 1.0f};
  auto material = [](const CallTrace& trace) {
    std::vector<std::string> calls;
    for (const Call& call : trace.calls)
      if (call.name.rfind("glMaterial", 0) == 0) calls.push_back(call.text());
    return calls;
  };
  auto one = makeBackend(32, 32);
  ASSERT_TRUE(one);
  DrawResult drawn = drawOn(*one, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  EXPECT_EQ(
      material(drawn.trace),
      std::vector<std::string>{"glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, {0.9, 0.1, 0.1, 1})"});

  s.model.twoSide = true;
  auto two = makeBackend(32, 32);
  ASSERT_TRUE(two);
  drawn = drawOn(*two, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  EXPECT_EQ(material(drawn.trace),
            (std::vector<std::string>{"glMaterialfv(GL_FRONT, GL_DIFFUSE, {0.9, 0.1, 0.1, 1})",
                                      "glMaterialfv(GL_BACK, GL_DIFFUSE, {0.1, 0.9, 0.1, 1})",
                                      "glMaterialfv(GL_BACK, GL_EMISSION, {0.1, 0.1, 0.1, 1})"}));
  EXPECT_EQ(drawn.trace.count("glLightModeli"), 1u);
}

// A per-object `lights` subset enables and disables lights between objects.
TEST(GlMinimalState, PerObjectLightSubsets) {
  scene::Scene s = defaultScene();
  scene::Light second = scene::defaultLight(1);
  second.diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
  s.lights = {scene::defaultLight(0), second};
  scene::Object a = s.objects[0], b = a, c = a;
  a.lights = std::vector<int>{0};
  b.lights = std::vector<int>{1};
  c.lights = std::vector<int>{1};
  b.translate = {1.0f, 0.0f, 0.0f};
  c.translate = {-1.0f, 0.0f, 0.0f};
  s.objects = {a, b, c};
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  DrawResult drawn = drawOn(*backend, s);
  ASSERT_TRUE(drawn.ok()) << drawn.error;
  std::vector<std::string> sequence;  // light switches and draws, in order
  for (const Call& call : drawn.trace.calls) {
    if (call.name == "glDrawElements") sequence.push_back("draw");
    if ((call.name == "glEnable" || call.name == "glDisable") && passes(call, "GL_LIGHT0"))
      sequence.push_back(call.text());
    if ((call.name == "glEnable" || call.name == "glDisable") && passes(call, "GL_LIGHT1"))
      sequence.push_back(call.text());
  }
  EXPECT_EQ(sequence,
            (std::vector<std::string>{"glEnable(GL_LIGHT0)", "draw", "glDisable(GL_LIGHT0)",
                                      "glEnable(GL_LIGHT1)", "draw", "draw"}));
  // Object `a` (light 0, white) is grey-white at its centre; `c` (light 1, red) has no green.
  const std::vector<float> rgba = pixels(*backend);
  const float* centre = &rgba[(16 * 32 + 16) * 4];
  EXPECT_GT(centre[1], 0.5f);
}

// The state belongs to the context: a second draw (by another Driver too) issues only what
// changed, and a context left in any state draws the same image as a fresh one.
TEST(GlMinimalState, SecondDrawIssuesOnlyChanges) {
  scene::Scene s = defaultScene();
  s.model.twoSide = true;
  s.objects[0].front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  s.objects[0].front.shininess = 20.0f;
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  const scene::PreparedScene prepared = scene::prepare(s);
  const DrawResult first = Driver(*backend).draw(s, prepared);
  ASSERT_TRUE(first.ok()) << first.error;
  const std::vector<float> firstImage = pixels(*backend);
  const DrawResult second = Driver(*backend).draw(s, prepared);
  ASSERT_TRUE(second.ok()) << second.error;
  EXPECT_TRUE(first.trace.fromDefaultState);
  EXPECT_FALSE(second.trace.fromDefaultState);
  EXPECT_EQ(callNames(second.trace),
            (std::vector<std::string>{"glClear", "glDrawElements", "glFinish"}))
      << second.trace.listing();
  EXPECT_EQ(pixels(*backend), firstImage);
}

// Meshes live in buffer objects: filled on the first draw, bound (not sent again) on the next,
// deleted when a frame no longer draws them; the images stay those of client arrays.
TEST(GlMinimalState, MeshesAreUploadedOnceAndDeletedWhenNoLongerDrawn) {
  scene::Scene s = defaultScene();
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  const scene::PreparedScene prepared = scene::prepare(s);
  const DrawResult first = Driver(*backend).draw(s, prepared);
  ASSERT_TRUE(first.ok()) << first.error;
  EXPECT_EQ(first.trace.count("glBufferData"), 3u);
  EXPECT_EQ(first.trace.bufferObjects,
            (std::vector<std::string>{"positions0Buffer", "normals0Buffer", "indices0Buffer"}));
  EXPECT_NE(first.trace.listing().find("glDrawElements(GL_TRIANGLES, 672, GL_UNSIGNED_INT, 0);"),
            std::string::npos)
      << first.trace.listing();
  const std::vector<float> image = pixels(*backend);
  const DrawResult again = Driver(*backend).draw(s, prepared);
  ASSERT_TRUE(again.ok()) << again.error;
  EXPECT_EQ(again.trace.count("glGenBuffers") + again.trace.count("glBufferData") +
                again.trace.count("glBindBuffer"),
            0u)
      << again.trace.listing();
  // Prepared again: equal contents, another mesh; its buffers are made, the old ones deleted.
  const scene::PreparedScene other = scene::prepare(s);
  const DrawResult third = Driver(*backend).draw(s, other);
  ASSERT_TRUE(third.ok()) << third.error;
  EXPECT_EQ(third.trace.count("glGenBuffers"), 3u);
  EXPECT_EQ(third.trace.count("glBufferData"), 3u);
  EXPECT_EQ(third.trace.count("glDeleteBuffers"), 3u);
  EXPECT_EQ(pixels(*backend), image);
  // From client memory (DrawOptions::bufferObjects false): no buffer calls, the same pixels.
  auto plain = makeBackend(32, 32);
  ASSERT_TRUE(plain);
  DrawOptions client;
  client.bufferObjects = false;
  const DrawResult fromClient = Driver(*plain).draw(s, prepared, client);
  ASSERT_TRUE(fromClient.ok()) << fromClient.error;
  EXPECT_EQ(fromClient.trace.count("glBindBuffer") + fromClient.trace.count("glGenBuffers"), 0u)
      << fromClient.trace.listing();
  EXPECT_NE(fromClient.trace.listing().find("glVertexPointer(3, GL_FLOAT, 0, positions0);"),
            std::string::npos);
  EXPECT_EQ(pixels(*plain), image);
  // The same context back to buffers: drawn from them again, the same pixels.
  const DrawResult back = Driver(*plain).draw(s, prepared);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.trace.count("glBufferData"), 3u);
  EXPECT_EQ(pixels(*plain), image);
}

// Bitwise equal float images.
bool sameImage(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(GlMinimalState, ContextLeftInAnyStateDrawsAsAFreshOne) {
  // Scene `busy` changes nearly every piece of state; `plain` is the default scene with a
  // second object. Drawn after `busy`, `plain` must undo exactly what matters.
  scene::Scene busy = defaultScene();
  busy.image.background = {0.2f, 0.0f, 0.0f, 1.0f};
  busy.model.ambient = {0.0f, 0.3f, 0.0f, 1.0f};
  busy.model.localViewer = true;
  busy.model.twoSide = true;
  busy.model.colorControl = scene::ColorControl::SeparateSpecular;
  busy.render.shade = scene::Shade::Flat;
  busy.render.normalize = scene::NormalMode::Normalize;
  scene::Light spot = scene::defaultLight(0);
  spot.position = {0.0f, 0.0f, 3.0f, 1.0f};
  spot.space = scene::LightSpace::World;
  spot.spotCutoff = 20.0f;
  spot.spotExponent = 3.0f;
  spot.attenuation = {1.0f, 0.2f, 0.0f};
  spot.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  scene::Light red = scene::defaultLight(3);
  red.diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
  busy.lights = {spot, scene::defaultLight(1), scene::defaultLight(2), red};
  busy.objects[0].front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  busy.objects[0].front.shininess = 50.0f;
  busy.objects[0].back = scene::Material{};
  busy.objects[0].back->emission = {0.0f, 0.0f, 0.4f, 1.0f};
  busy.objects[0].scale = {0.5f, 0.5f, 0.5f};

  scene::Scene plain = defaultScene();
  plain.objects.push_back(plain.objects[0]);
  plain.objects[1].translate = {0.5f, 0.5f, 1.0f};
  plain.objects[1].front.diffuse = {0.2f, 0.2f, 0.9f, 1.0f};

  for (const auto& [before, after] : {std::pair{&busy, &plain}, std::pair{&plain, &busy}}) {
    auto fresh = makeBackend(32, 32);
    auto used = makeBackend(32, 32);
    ASSERT_TRUE(fresh && used);
    ASSERT_TRUE(drawOn(*fresh, *after).ok());
    ASSERT_TRUE(drawOn(*used, *before).ok());
    const DrawResult again = drawOn(*used, *after);
    ASSERT_TRUE(again.ok()) << again.error;
    EXPECT_TRUE(sameImage(pixels(*used), pixels(*fresh)))
        << (after == &plain ? "plain after busy" : "busy after plain") << "\n"
        << again.trace.listing();
  }
}

// A GL error provoked through the Driver (a hand-made scene bypassing the loader's range
// checks) is reported with the call, its arguments and the error, and the draw stops there.
TEST(GlMinimalState, GlErrorNamesTheCall) {
  scene::Scene s = defaultScene();
  s.objects[0].front.shininess = 200.0f;  // GL accepts [0, 128] (§2.14.1): GL_INVALID_VALUE
  auto backend = makeBackend(32, 32);
  ASSERT_TRUE(backend);
  DrawResult drawn = drawOn(*backend, s);
  EXPECT_FALSE(drawn.ok());
  EXPECT_EQ(drawn.error, "glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 200): GL_INVALID_VALUE");
  ASSERT_FALSE(drawn.trace.calls.empty());
  EXPECT_EQ(drawn.trace.calls.back().name, "glMaterialf");
  EXPECT_EQ(drawn.trace.count("glDrawElements"), 0u);
  EXPECT_EQ(drawn.trace.count("glFinish"), 0u);

  // A spot exponent over 128 fails in glLightf, named with its light.
  scene::Scene spot = defaultScene();
  spot.lights[0].spotCutoff = 30.0f;
  spot.lights[0].spotExponent = 129.0f;
  drawn = drawOn(*backend, spot);
  EXPECT_EQ(drawn.error, "glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 129): GL_INVALID_VALUE");

  // The refused values did not enter the Driver's idea of the state: the same context then
  // draws a valid scene exactly as a fresh one does.
  scene::Scene valid = defaultScene();
  valid.lights[0].spotCutoff = 30.0f;
  valid.lights[0].spotExponent = 2.0f;
  valid.objects[0].front.shininess = 100.0f;
  valid.objects[0].front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  ASSERT_TRUE(drawOn(*backend, valid).ok());
  auto fresh = makeBackend(32, 32);
  ASSERT_TRUE(fresh);
  ASSERT_TRUE(drawOn(*fresh, valid).ok());
  EXPECT_TRUE(sameImage(pixels(*backend), pixels(*fresh)));
}

TEST(GlMinimalState, InputsGlCannotCheckAreErrors) {
  scene::Scene s = defaultScene();
  auto backend = makeBackend(16, 16);
  ASSERT_TRUE(backend);
  DrawResult drawn = drawOn(*backend, s);  // prepared at 32x32 for a 16x16 buffer
  EXPECT_EQ(drawn.error, "prepared for 32x32, the buffer is 16x16");
  EXPECT_TRUE(drawn.trace.calls.empty());
  s.image.width = s.image.height = 16;
  s.objects[0].lights = std::vector<int>{0, 3};
  drawn = drawOn(*backend, s);
  EXPECT_NE(drawn.error.find("names light 3"), std::string::npos) << drawn.error;
}

}  // namespace
}  // namespace lightlab::gl
