// The key and the GL driver decide apart, and agree. Scene::key derives the LightingKey from the
// scene's values (scene::lightKey); the reference compiles its kernels from it. The Driver
// decides what to issue from the same values against GL's defaults (lib/gl/driver.cpp) and never
// reads the key, so that a wrong key cannot make both renderers agree on a wrong picture.
//
// Replaying the calls a scene issues from a fresh context (GL's initial state, Table 2.10 of the
// GL 2.1 specification, plus every glEnable/glDisable, glLight*, glLightModel* and glMaterial*
// the trace holds) gives the state GL lights each object with. At each object's glDrawElements
// it must be what scene.key(object) says, on every gallery scene (app/scenes), every test scene
// (tests/scenes/*.toml, tests/cli/scenes) that GL renders, and a few built here for the bits the
// gallery never sets:
//   light i enabled                     iff key.lights[i].enabled
//   GL_POSITION's w != 0                iff positional
//   GL_SPOT_CUTOFF != 180               iff spot
//   attenuation != (1, 0, 0)            iff attenuated (the driver issues none for w = 0)
//   GL_LIGHT_MODEL_LOCAL_VIEWER         iff localViewer, likewise two-side, separate specular
//   GL_NORMALIZE, GL_RESCALE_NORMAL     iff normalize, rescale
//   an enabled light's GL_SPECULAR and the material's (front; back with two-sided lighting)
//   both non-zero in rgb                iff specular
#include "gl/backend.h"
#include "gl/call_trace.h"
#include "gl/driver.h"
#include "gl_test_backend.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace lightlab::gl {
namespace {

using test_support::makeBackend;
using test_support::processDriver;

// GL's lighting state as the calls leave it; initial values of Table 2.10.
struct GlLight {
  bool enabled = false;
  glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};
  float spotCutoff = 180.0f;
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};  // light 0: (1, 1, 1, 1)
};
struct GlState {
  std::array<GlLight, scene::kMaxLights> lights{};
  bool localViewer = false, twoSide = false, separateSpecular = false;
  bool normalize = false, rescale = false;
  glm::vec4 frontSpecular{0.0f, 0.0f, 0.0f, 1.0f}, backSpecular{0.0f, 0.0f, 0.0f, 1.0f};
  GlState() { lights[0].specular = glm::vec4(1.0f); }
};

std::string enumAt(const Call& call, std::size_t i) {
  if (i >= call.args.size()) return "";
  const auto* e = std::get_if<EnumArg>(&call.args[i]);
  return e ? e->name : "";
}
std::vector<float> floatsAt(const Call& call, std::size_t i) {
  if (i >= call.args.size()) return {};
  const auto* v = std::get_if<std::vector<float>>(&call.args[i]);
  return v ? *v : std::vector<float>{};
}
double numberAt(const Call& call, std::size_t i) {
  if (i >= call.args.size()) return 0;
  if (const auto* d = std::get_if<double>(&call.args[i])) return *d;
  if (const auto* n = std::get_if<std::int64_t>(&call.args[i])) return double(*n);
  return 0;
}
// GL_LIGHT0 … GL_LIGHT7 → 0 … 7; anything else (GL_LIGHTING) → −1.
int lightIndex(const std::string& name) {
  if (name.size() != 9 || name.rfind("GL_LIGHT", 0) != 0) return -1;
  const int i = name[8] - '0';
  return i >= 0 && i < scene::kMaxLights ? i : -1;
}
glm::vec4 vec4Of(const std::vector<float>& v) {
  return v.size() == 4 ? glm::vec4(v[0], v[1], v[2], v[3]) : glm::vec4(-1.0f);
}

// Applies one call to the state; returns a complaint for a lighting call it does not know.
std::string apply(GlState& gl, const Call& call) {
  const std::string& name = call.name;
  if (name == "glEnable" || name == "glDisable") {
    const bool on = name == "glEnable";
    const std::string cap = enumAt(call, 0);
    if (const int i = lightIndex(cap); i >= 0) gl.lights[std::size_t(i)].enabled = on;
    if (cap == "GL_NORMALIZE") gl.normalize = on;
    if (cap == "GL_RESCALE_NORMAL") gl.rescale = on;
    return "";
  }
  if (name == "glLightfv" || name == "glLightf") {
    const int i = lightIndex(enumAt(call, 0));
    if (i < 0) return "unknown light in " + call.text();
    GlLight& l = gl.lights[std::size_t(i)];
    const std::string pname = enumAt(call, 1);
    if (name == "glLightfv") {
      if (pname == "GL_POSITION") l.position = vec4Of(floatsAt(call, 2));
      if (pname == "GL_SPECULAR") l.specular = vec4Of(floatsAt(call, 2));
      return "";
    }
    const float v = float(numberAt(call, 2));
    if (pname == "GL_SPOT_CUTOFF") l.spotCutoff = v;
    if (pname == "GL_CONSTANT_ATTENUATION") l.attenuation.x = v;
    if (pname == "GL_LINEAR_ATTENUATION") l.attenuation.y = v;
    if (pname == "GL_QUADRATIC_ATTENUATION") l.attenuation.z = v;
    return "";
  }
  if (name == "glLightModeli") {
    const std::string pname = enumAt(call, 0), value = enumAt(call, 1);
    if (pname == "GL_LIGHT_MODEL_LOCAL_VIEWER") gl.localViewer = value == "GL_TRUE";
    if (pname == "GL_LIGHT_MODEL_TWO_SIDE") gl.twoSide = value == "GL_TRUE";
    if (pname == "GL_LIGHT_MODEL_COLOR_CONTROL")
      gl.separateSpecular = value == "GL_SEPARATE_SPECULAR_COLOR";
    return "";
  }
  if (name == "glMaterialfv") {
    const std::string face = enumAt(call, 0);
    if (enumAt(call, 1) != "GL_SPECULAR") return "";
    const glm::vec4 v = vec4Of(floatsAt(call, 2));
    if (face == "GL_FRONT" || face == "GL_FRONT_AND_BACK") gl.frontSpecular = v;
    if (face == "GL_BACK" || face == "GL_FRONT_AND_BACK") gl.backSpecular = v;
    return "";
  }
  if (name == "glLightModelfv" || name == "glMaterialf") return "";  // ambient, shininess
  if (name.rfind("glLight", 0) == 0 || name.rfind("glMaterial", 0) == 0 ||
      name.rfind("glColorMaterial", 0) == 0)
    return "a lighting call this test does not replay: " + call.text();
  return "";
}

bool rgbNonZero(const glm::vec4& c) { return c.r != 0.0f || c.g != 0.0f || c.b != 0.0f; }

// How often each bit was seen set and clear, over every object drawn.
struct Coverage {
  std::map<std::string, std::array<int, 2>> seen;
  void note(const std::string& bit, bool value) { ++seen[bit][value ? 1 : 0]; }
};

// The disagreements between GL's state and the key, one line each.
std::vector<std::string> disagreements(const GlState& gl, const scene::LightingKey& key,
                                       Coverage& coverage) {
  std::vector<std::string> out;
  auto check = [&](const std::string& what, bool glSays, bool keySays) {
    coverage.note(what, keySays);
    if (glSays != keySays)
      out.push_back(what + ": GL " + (glSays ? "yes" : "no") + ", key " + (keySays ? "yes" : "no"));
  };
  int enabled = 0;
  bool lightSpecular = false;
  for (int i = 0; i < scene::kMaxLights; ++i) {
    const GlLight& l = gl.lights[std::size_t(i)];
    const scene::LightKey& k = key.lights[std::size_t(i)];
    const std::string light = "light " + std::to_string(i);
    if (l.enabled != k.enabled) {
      out.push_back(light + " enabled: GL " + (l.enabled ? "yes" : "no") + ", key " +
                    (k.enabled ? "yes" : "no"));
    }
    if (!l.enabled) continue;
    ++enabled;
    lightSpecular = lightSpecular || rgbNonZero(l.specular);
    check(light + " positional (GL_POSITION w != 0)", l.position.w != 0.0f, k.positional);
    check(light + " spot (GL_SPOT_CUTOFF != 180)", l.spotCutoff != 180.0f, k.spot);
    check(light + " attenuated (attenuation != (1, 0, 0))",
          l.attenuation != glm::vec3(1.0f, 0.0f, 0.0f), k.attenuated);
  }
  if (enabled != key.lightCount)
    out.push_back("light count: GL " + std::to_string(enabled) + ", key " +
                  std::to_string(key.lightCount));
  check("local viewer", gl.localViewer, key.localViewer);
  check("two-side", gl.twoSide, key.twoSide);
  check("separate specular", gl.separateSpecular, key.separateSpecular);
  check("GL_NORMALIZE", gl.normalize, key.normalize);
  check("GL_RESCALE_NORMAL", gl.rescale, key.rescale);
  const bool materialSpecular =
      rgbNonZero(gl.frontSpecular) || (gl.twoSide && rgbNonZero(gl.backSpecular));
  check("specular", lightSpecular && materialSpecular, key.specular);
  return out;
}

// Draws the scene on a fresh context and checks every object's draw against its key; returns
// how many objects were drawn.
int checkScene(const std::string& label, const scene::Scene& s, Coverage& coverage) {
  constexpr int kSize = 32;  // the image size changes no lighting call
  auto backend = makeBackend(kSize, kSize);
  if (!backend) return 0;
  const scene::PreparedScene prepared = scene::prepare(s, kSize, kSize);
  DrawOptions options;
  options.traceData = false;
  const DrawResult drawn = Driver(*backend).draw(s, prepared, options);
  EXPECT_TRUE(drawn.ok()) << label << ": " << drawn.error;
  EXPECT_TRUE(drawn.trace.fromDefaultState) << label;
  // The k-th glDrawElements draws the k-th object with a non-empty mesh (Driver::draw).
  std::vector<std::size_t> drawnObjects;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const scene::Mesh& mesh = *prepared.objects[k].mesh;
    if (!mesh.indices.empty() && !mesh.positions.empty()) drawnObjects.push_back(k);
  }
  GlState gl;
  std::size_t draws = 0;
  for (const Call& call : drawn.trace.calls) {
    const std::string complaint = apply(gl, call);
    EXPECT_TRUE(complaint.empty()) << label << ": " << complaint;
    if (call.name != "glDrawElements") continue;
    if (draws >= drawnObjects.size()) {
      ADD_FAILURE() << label << ": more draws than objects\n" << drawn.trace.listing();
      break;
    }
    const std::size_t object = drawnObjects[draws++];
    const std::vector<std::string> wrong = disagreements(gl, s.key(object), coverage);
    std::ostringstream message;
    for (const std::string& w : wrong) message << "\n  " << w;
    EXPECT_TRUE(wrong.empty()) << label << ", object " << object
                               << ": GL's state and the key disagree:" << message.str() << "\n"
                               << drawn.trace.listing();
  }
  EXPECT_EQ(draws, drawnObjects.size()) << label;
  return int(draws);
}

std::vector<std::filesystem::path> sceneFiles(const std::string& folder) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path dir = std::filesystem::path(LIGHTLAB_SOURCE_DIR) / folder;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Scenes for what the gallery never sets: GL_RESCALE_NORMAL, a directional spot whose
// attenuation GL ignores, the back material's specular alone, a black light specular under a
// white material, per-object subsets of lights of every kind.
std::vector<std::pair<std::string, scene::Scene>> builtScenes() {
  scene::Scene base;
  base.lights = {scene::defaultLight(0)};
  scene::Object sphere;
  sphere.mesh.slices = 12;
  sphere.mesh.stacks = 6;
  sphere.front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  sphere.front.shininess = 20.0f;
  base.objects = {sphere};
  std::vector<std::pair<std::string, scene::Scene>> scenes;

  scene::Scene rescale = base;
  rescale.render.normalize = scene::NormalMode::Rescale;
  rescale.objects[0].scale = {0.5f, 0.5f, 0.5f};
  scenes.emplace_back("rescale", rescale);

  scene::Scene directionalSpot = base;
  scene::Light spot = scene::defaultLight(1);
  spot.position = {0.0f, 1.0f, 1.0f, 0.0f};
  spot.spotCutoff = 45.0f;
  spot.spotDirection = {0.0f, -1.0f, -1.0f};
  spot.attenuation = {2.0f, 0.5f, 0.0f};  // no effect on a directional light (§2.14.1)
  spot.diffuse = {0.5f, 0.5f, 0.5f, 1.0f};
  directionalSpot.lights.push_back(spot);
  scenes.emplace_back("directional spot, attenuation ignored", directionalSpot);

  scene::Scene backOnly = base;
  backOnly.model.twoSide = true;
  backOnly.objects[0].front.specular = {0.0f, 0.0f, 0.0f, 1.0f};
  backOnly.objects[0].back = scene::Material{};
  backOnly.objects[0].back->specular = {1.0f, 1.0f, 1.0f, 1.0f};
  scenes.emplace_back("two-sided, back specular only", backOnly);

  scene::Scene backIgnored = backOnly;
  backIgnored.model.twoSide = false;  // the back material is unused: no specular
  scenes.emplace_back("one-sided, back specular only", backIgnored);

  scene::Scene blackLight = base;
  blackLight.lights[0].specular = {0.0f, 0.0f, 0.0f, 1.0f};
  scenes.emplace_back("black light specular", blackLight);

  scene::Scene subsets = base;
  scene::Light positional = scene::defaultLight(1);
  positional.position = {2.0f, 2.0f, 2.0f, 1.0f};
  positional.diffuse = {0.5f, 0.5f, 0.5f, 1.0f};
  positional.specular = {0.5f, 0.5f, 0.5f, 1.0f};
  scene::Light attenuatedSpot = positional;
  attenuatedSpot.position = {-2.0f, 2.0f, 2.0f, 2.0f};
  attenuatedSpot.space = scene::LightSpace::World;
  attenuatedSpot.spotCutoff = 30.0f;
  attenuatedSpot.spotDirection = {1.0f, -1.0f, -1.0f};
  attenuatedSpot.attenuation = {1.0f, 0.0f, 0.25f};
  subsets.lights = {scene::defaultLight(0), positional, attenuatedSpot};
  subsets.objects = {sphere, sphere, sphere};
  subsets.objects[0].lights = std::vector<int>{1};
  subsets.objects[1].lights = std::vector<int>{0, 2};
  subsets.objects[1].translate = {1.0f, 0.0f, 0.0f};
  subsets.objects[2].lights = std::vector<int>{};
  subsets.objects[2].translate = {-1.0f, 0.0f, 0.0f};
  scenes.emplace_back("per-object light subsets", subsets);
  return scenes;
}

TEST(GlKeyAgreement, DriverAndKeyAgreeOnEveryScene) {
  Coverage coverage;
  int scenes = 0, objects = 0, refused = 0;
  for (const std::string folder : {"app/scenes", "tests/scenes", "tests/cli/scenes"}) {
    for (const std::filesystem::path& file : sceneFiles(folder)) {
      const scene::LoadResult loaded = scene::loadScene(file.string());
      ASSERT_TRUE(loaded.ok()) << file;
      if (!scene::glRefusals(*loaded.scene).empty()) {  // target = "reference", the models
        ++refused;
        continue;
      }
      objects += checkScene(folder + "/" + file.filename().string(), *loaded.scene, coverage);
      ++scenes;
    }
  }
  for (const auto& [label, s] : builtScenes()) {
    objects += checkScene(label, s, coverage);
    ++scenes;
  }
  std::cout << "[ gl_key_agreement ] " << scenes << " scenes (" << refused << " files GL refuses), "
            << objects << " objects drawn\n";
  EXPECT_GE(scenes, 30);
  // Not vacuous: every bit the test compares was seen set and clear.
  for (const std::string bit : {"local viewer", "two-side", "separate specular", "GL_NORMALIZE",
                                "GL_RESCALE_NORMAL", "specular"}) {
    EXPECT_GT(coverage.seen[bit][0], 0) << bit << " never clear";
    EXPECT_GT(coverage.seen[bit][1], 0) << bit << " never set";
  }
  for (const std::string kind : {"positional", "spot", "attenuated"}) {
    std::array<int, 2> total{};
    for (const auto& [bit, n] : coverage.seen) {
      if (bit.find(" " + kind + " (") == std::string::npos) continue;
      total[0] += n[0];
      total[1] += n[1];
    }
    EXPECT_GT(total[0], 0) << kind << " never clear";
    EXPECT_GT(total[1], 0) << kind << " never set";
  }
}

}  // namespace
}  // namespace lightlab::gl
