// The scene writer round-trips: parseScene(writeScene(s)) gives back s, value by value and bit
// for bit (floats are written as the shortest decimal that reads back as the same float), for
// every gallery scene, every test scene and scenes that set every key the writer knows. Writing
// the scene read back gives the same text again.
#include "scene/write.h"

#include "scene/load.h"
#include "scene/ranges.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace lightlab::scene {
namespace {

// Equal bit for bit: -0 is not +0 here, as the Driver compares state.
void same(const std::string& what, float a, float b) {
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a), std::bit_cast<std::uint32_t>(b))
      << what << ": " << a << " was written, " << b << " read back";
}
template <int N>
void same(const std::string& what, const glm::vec<N, float>& a, const glm::vec<N, float>& b) {
  for (int i = 0; i < N; ++i) same(what + "[" + std::to_string(i) + "]", a[i], b[i]);
}
void same(const std::string& what, const Material& a, const Material& b) {
  same(what + ".ambient", a.ambient, b.ambient);
  same(what + ".diffuse", a.diffuse, b.diffuse);
  same(what + ".specular", a.specular, b.specular);
  same(what + ".emission", a.emission, b.emission);
  same(what + ".shininess", a.shininess, b.shininess);
}

// Every field of scene.h's Scene but name and sourcePath (they come from the file's name).
void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.info.title, b.info.title);
  EXPECT_EQ(a.info.notice, b.info.notice);
  EXPECT_EQ(a.info.lecture, b.info.lecture);
  EXPECT_EQ(a.image.width, b.image.width);
  EXPECT_EQ(a.image.height, b.image.height);
  same("image.background", a.image.background, b.image.background);
  EXPECT_EQ(a.camera.projection, b.camera.projection);
  same("camera.eye", a.camera.eye, b.camera.eye);
  same("camera.center", a.camera.center, b.camera.center);
  same("camera.up", a.camera.up, b.camera.up);
  same("camera.fov_y", a.camera.fovY, b.camera.fovY);
  same("camera.ortho", a.camera.ortho, b.camera.ortho);
  same("camera.near", a.camera.zNear, b.camera.zNear);
  same("camera.far", a.camera.zFar, b.camera.zFar);
  same("model.ambient", a.model.ambient, b.model.ambient);
  EXPECT_EQ(a.model.localViewer, b.model.localViewer);
  EXPECT_EQ(a.model.twoSide, b.model.twoSide);
  EXPECT_EQ(a.model.colorControl, b.model.colorControl);
  EXPECT_EQ(a.render.shade, b.render.shade);
  EXPECT_EQ(a.render.normalize, b.render.normalize);
  EXPECT_EQ(a.render.target, b.render.target);
  EXPECT_EQ(a.render.specularModel, b.render.specularModel);
  EXPECT_EQ(a.render.attenuationModel, b.render.attenuationModel);
  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (std::size_t i = 0; i < a.lights.size(); ++i) {
    const Light& x = a.lights[i];
    const Light& y = b.lights[i];
    const std::string p = "lights[" + std::to_string(i) + "]";
    same(p + ".position", x.position, y.position);
    EXPECT_EQ(x.space, y.space) << p;
    same(p + ".ambient", x.ambient, y.ambient);
    same(p + ".diffuse", x.diffuse, y.diffuse);
    same(p + ".specular", x.specular, y.specular);
    same(p + ".spot_direction", x.spotDirection, y.spotDirection);
    same(p + ".spot_exponent", x.spotExponent, y.spotExponent);
    same(p + ".spot_cutoff", x.spotCutoff, y.spotCutoff);
    same(p + ".attenuation", x.attenuation, y.attenuation);
    EXPECT_EQ(x.attenuationModel, y.attenuationModel) << p;
    EXPECT_EQ(x.spotModel, y.spotModel) << p;
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const Object& x = a.objects[i];
    const Object& y = b.objects[i];
    const std::string p = "objects[" + std::to_string(i) + "]";
    EXPECT_EQ(x.mesh.kind, y.mesh.kind) << p;
    EXPECT_EQ(x.mesh.slices, y.mesh.slices) << p;
    EXPECT_EQ(x.mesh.stacks, y.mesh.stacks) << p;
    EXPECT_EQ(x.mesh.sides, y.mesh.sides) << p;
    EXPECT_EQ(x.mesh.rings, y.mesh.rings) << p;
    same(p + ".inner_radius", x.mesh.innerRadius, y.mesh.innerRadius);
    same(p + ".outer_radius", x.mesh.outerRadius, y.mesh.outerRadius);
    EXPECT_EQ(x.mesh.divisions, y.mesh.divisions) << p;
    EXPECT_EQ(x.mesh.capped, y.mesh.capped) << p;
    same(p + ".translate", x.translate, y.translate);
    ASSERT_EQ(x.rotate.has_value(), y.rotate.has_value()) << p;
    if (x.rotate) {
      same(p + ".rotate.angle", x.rotate->angle, y.rotate->angle);
      same(p + ".rotate.axis", x.rotate->axis, y.rotate->axis);
    }
    same(p + ".scale", x.scale, y.scale);
    same(p + ".material", x.front, y.front);
    ASSERT_EQ(x.back.has_value(), y.back.has_value()) << p;
    if (x.back) same(p + ".back_material", *x.back, *y.back);
    EXPECT_EQ(x.lights, y.lights) << p;
    EXPECT_EQ(x.specularModel, y.specularModel) << p;
    same(p + ".roughness", x.roughness, y.roughness);
    same(p + ".refractive_index", x.refractiveIndex, y.refractiveIndex);
  }
}

// Writes `s`, reads it back, compares every value; then writes the scene read back: the same
// text.
void expectRoundTrip(const Scene& s) {
  const std::string text = writeScene(s, "round trip");
  const LoadResult back = parseScene(text, "written.toml");
  ASSERT_TRUE(back.ok()) << back.diagnostics.front().format() << "\n" << text;
  expectSameScene(s, *back.scene);
  EXPECT_EQ(writeScene(*back.scene, "round trip"), text);
}

std::vector<std::filesystem::path> tomlFiles(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void expectFilesRoundTrip(const std::vector<std::filesystem::path>& files) {
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    const LoadResult loaded = loadScene(path.string());
    ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.front().format();
    expectRoundTrip(*loaded.scene);
  }
}

TEST(SceneWrite, GalleryRoundTrips) {
  const auto files = tomlFiles(LIGHTLAB_SOURCE_DIR "/app/scenes");
  ASSERT_GE(files.size(), 20u);
  expectFilesRoundTrip(files);
}

TEST(SceneWrite, TestScenesRoundTrip) {
  const auto files = tomlFiles(LIGHTLAB_SOURCE_DIR "/tests/cli/scenes");
  ASSERT_GE(files.size(), 1u);
  expectFilesRoundTrip(files);
}

TEST(SceneWrite, DefaultSceneRoundTrips) {
  Scene s;
  s.objects.emplace_back();
  expectRoundTrip(s);
}

// GL's ranges at their limits and the floats that are hardest to write: -0, the smallest
// subnormal, the largest float, thirds, integers beyond 2^24.
TEST(SceneWrite, EdgeValuesRoundTripBitwise) {
  Scene s;
  s.info = {"edge values", "", "2.14.1"};
  s.image.background = {-0.0f, std::numeric_limits<float>::denorm_min(), 1.0f / 3.0f, 1.0f};
  s.camera.fovY = std::nextafter(180.0f, 0.0f);
  s.camera.zNear = 1e-30f;
  s.camera.zFar = 3.4e38f;
  Light l = defaultLight(0);
  l.position = {0.1f, -1e-30f, 3.4e38f, 1.0f};
  l.diffuse = {1.0f / 3.0f, 0.7f, 16777217.0f, 1.0f};
  l.spotCutoff = kGlMaxSpotCutoff;
  l.spotExponent = kGlMaxSpotExponent;
  l.attenuation = {-0.0f, std::numeric_limits<float>::denorm_min(), 1.0f};
  s.lights.push_back(l);
  Light off = defaultLight(1);
  off.spotCutoff = -0.0f;
  off.spotExponent = -0.0f;
  s.lights.push_back(off);
  Object o;
  o.front.shininess = kGlMaxShininess;
  o.front.emission = {0.0f, 0.0f, 0.0f, -0.0f};
  o.translate = {-0.0f, 1e-45f, -3.4e38f};
  s.objects.push_back(o);
  o.front.shininess = -0.0f;
  s.objects.push_back(o);
  expectRoundTrip(s);
}

// Every key the writer knows, with values unlike the defaults: the lecture's models, GL's
// ranges lifted (target = "reference"), every mesh kind, rotations, back materials, per-object
// lights, world-fixed lights, an ortho camera.
TEST(SceneWrite, EveryKeyRoundTrips) {
  Scene s;
  s.info = {"every key", "what to see", "7.4"};
  s.image = {320, 200, {0.125f, 0.25f, 0.5f, 0.75f}};
  s.camera.projection = Projection::Ortho;
  s.camera.eye = {1.0f, 2.0f, 3.0f};
  s.camera.center = {0.1f, 0.2f, 0.3f};
  s.camera.up = {0.0f, 0.0f, 1.0f};
  s.camera.fovY = 30.0f;
  s.camera.ortho = {-2.5f, 2.5f, -1.25f, 1.5f};
  s.camera.zNear = 0.5f;
  s.camera.zFar = 50.0f;
  s.model = {{0.3f, 0.2f, 0.1f, 0.9f}, true, true, ColorControl::SeparateSpecular};
  s.render.shade = Shade::Phong;
  s.render.normalize = NormalMode::Rescale;
  s.render.target = Target::Reference;
  s.render.specularModel = SpecularModel::TorranceSparrow;
  s.render.attenuationModel = AttenuationModel::Clamped;

  Light directional = defaultLight(0);
  directional.position = {0.3f, 0.4f, 0.5f, 0.0f};
  directional.attenuationModel = AttenuationModel::GL;  // a directional light may say "gl"
  directional.spotExponent = 200.0f;                    // beyond GL's 128: reference only
  directional.spotCutoff = 120.0f;                      // between 90 and 180: reference only
  directional.spotDirection = {0.0f, -1.0f, 0.0f};
  s.lights.push_back(directional);
  Light world = defaultLight(1);
  world.position = {1.0f, 2.0f, -3.0f, 1.0f};
  world.space = LightSpace::World;
  world.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  world.diffuse = {0.9f, 0.8f, 0.7f, 1.0f};
  world.specular = {0.5f, 0.6f, 0.7f, 0.8f};
  world.attenuationModel = AttenuationModel::InverseSquare;  // takes no coefficients
  s.lights.push_back(world);
  Light warn = defaultLight(2);
  warn.position = {0.0f, 3.0f, 0.0f, 2.0f};
  warn.spotModel = SpotModel::Warn;
  warn.spotCutoff = 60.0f;
  warn.spotExponent = 7.5f;
  warn.attenuation = {0.5f, 0.25f, 0.125f};  // [render]'s clamped model uses them
  s.lights.push_back(warn);
  Light observer = defaultLight(3);
  observer.position = {-1.0f, 0.0f, 1.0f, 1.0f};
  observer.attenuationModel = AttenuationModel::Observer;
  s.lights.push_back(observer);

  Object torus;
  torus.mesh.kind = MeshKind::Torus;
  torus.mesh.sides = 7;
  torus.mesh.rings = 9;
  torus.mesh.innerRadius = 0.3f;
  torus.mesh.outerRadius = 1.1f;
  torus.translate = {1.0f, -1.0f, 0.5f};
  torus.rotate = Rotation{33.0f, {1.0f, 1.0f, 0.0f}};
  torus.scale = {2.0f, 1.0f, 0.5f};
  torus.front.shininess = 1000.0f;  // beyond GL's 128: reference only
  torus.back = Material{};
  torus.back->diffuse = {0.1f, 0.9f, 0.1f, 1.0f};
  torus.lights = std::vector<int>{0, 2};
  torus.specularModel = SpecularModel::Phong;
  torus.roughness = 0.5f;
  torus.refractiveIndex = 1.7f;
  s.objects.push_back(torus);
  Object cylinder;
  cylinder.mesh.kind = MeshKind::Cylinder;
  cylinder.mesh.slices = 5;
  cylinder.mesh.stacks = 1;
  cylinder.mesh.capped = true;
  cylinder.lights = std::vector<int>{};
  s.objects.push_back(cylinder);
  Object cube;
  cube.mesh.kind = MeshKind::Cube;
  cube.mesh.divisions = 3;
  cube.specularModel = SpecularModel::Blinn;
  s.objects.push_back(cube);
  Object plane;
  plane.mesh.kind = MeshKind::Plane;
  plane.mesh.divisions = 2;
  s.objects.push_back(plane);
  Object sphere;
  sphere.mesh.slices = 3;
  sphere.mesh.stacks = 2;
  s.objects.push_back(sphere);
  expectRoundTrip(s);
}

TEST(SceneWrite, HostileStringsStayStrings) {
  Scene s;
  s.info.title = "quote \" backslash \\ newline \n tab \t end \x7f";
  s.info.notice = "# not a comment ]] [scene]";
  s.info.lecture = "é 7.2";
  const LoadResult back = parseScene(writeScene(s), "t.toml");
  ASSERT_TRUE(back.ok()) << back.diagnostics.front().format();
  EXPECT_EQ(back.scene->info.title, s.info.title);
  EXPECT_EQ(back.scene->info.notice, s.info.notice);
  EXPECT_EQ(back.scene->info.lecture, s.info.lecture);
}

// The header: every line a comment (the stability reproductions write several), the values
// untouched by it.
TEST(SceneWrite, HeaderLinesAreComments) {
  Scene s;
  s.objects.emplace_back();
  const std::string header = "first line\nsecond = 2 \"not a key\"\n[not a table]";
  const std::string text = writeScene(s, header);
  EXPECT_EQ(text.rfind("# first line\n# second = 2 \"not a key\"\n# [not a table]\n", 0), 0u)
      << text;
  const LoadResult back = parseScene(text, "t.toml");
  ASSERT_TRUE(back.ok()) << back.diagnostics.front().format();
  expectSameScene(s, *back.scene);
  EXPECT_EQ(text.substr(text.find("[scene]")), writeScene(s).substr(writeScene(s).find("[scene]")));
}

TEST(SceneWrite, FloatsAsTomlFloats) {
  EXPECT_EQ(writeFloat(1.0f), "1.0");
  EXPECT_EQ(writeFloat(-0.0f), "-0.0");
  EXPECT_EQ(writeFloat(128.0f), "128.0");
  EXPECT_EQ(writeFloat(0.1f), "0.1");
  EXPECT_EQ(writeFloat(std::nextafter(128.0f, 200.0f)), "128.00002");
  EXPECT_EQ(writeFloat(1e20f), "1e+20");
  EXPECT_EQ(writeFloat(std::numeric_limits<float>::infinity()), "inf");
  EXPECT_EQ(writeFloat(-std::numeric_limits<float>::infinity()), "-inf");
  EXPECT_EQ(writeFloat(std::numeric_limits<float>::quiet_NaN()), "nan");
  EXPECT_EQ(writeVector(glm::vec3(0.5f, -2.0f, 3.0f)), "[0.5, -2.0, 3.0]");
}

}  // namespace
}  // namespace lightlab::scene
