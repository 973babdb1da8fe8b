// Loading scene files: GL's defaults, every key of the format, grids, and the gallery.
#include "scene/load.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace lightlab::scene {
namespace {

namespace fs = std::filesystem;

Scene parseOk(std::string_view text, const std::string& name = "test.toml") {
  const LoadResult result = parseScene(text, name);
  for (const Diagnostic& d : result.diagnostics) ADD_FAILURE() << d.format();
  EXPECT_TRUE(result.ok());
  return result.scene.value_or(Scene{});
}

// Values below are written in the file as decimals and compared with the float the loader must
// produce from them (TOML double → float, one rounding), so equality with the same literal as
// float is exact: EXPECT_EQ is right.

TEST(SceneLoad, EmptyFileHasGlDefaults) {
  const Scene s = parseOk("", "dir/empty-scene.toml");
  EXPECT_EQ(s.name, "empty-scene");
  EXPECT_EQ(s.sourcePath, "dir/empty-scene.toml");
  EXPECT_EQ(s.image.width, 512);
  EXPECT_EQ(s.image.height, 512);
  EXPECT_EQ(s.image.background, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(s.camera.projection, Projection::Perspective);
  EXPECT_EQ(s.camera.eye, glm::vec3(0, 0, 5));
  EXPECT_EQ(s.camera.fovY, 45.0f);
  EXPECT_EQ(s.model.ambient, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));  // Table 2.10 (6.x)
  EXPECT_FALSE(s.model.localViewer);
  EXPECT_FALSE(s.model.twoSide);
  EXPECT_EQ(s.model.colorControl, ColorControl::Single);
  EXPECT_EQ(s.render.shade, Shade::Smooth);
  EXPECT_EQ(s.render.normalize, NormalMode::None);
  EXPECT_EQ(s.render.target, Target::GL);
  EXPECT_TRUE(s.lights.empty());
  EXPECT_TRUE(s.objects.empty());
}

TEST(SceneLoad, AbsentLightKeysTakeTable210) {
  const Scene s = parseOk("[[lights]]\n[[lights]]\n");
  ASSERT_EQ(s.lights.size(), 2u);
  const Light& l0 = s.lights[0];
  EXPECT_EQ(l0.position, glm::vec4(0, 0, 1, 0));
  EXPECT_EQ(l0.ambient, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(l0.diffuse, glm::vec4(1, 1, 1, 1));  // only light 0 is white
  EXPECT_EQ(l0.specular, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(l0.spotDirection, glm::vec3(0, 0, -1));
  EXPECT_EQ(l0.spotExponent, 0.0f);
  EXPECT_EQ(l0.spotCutoff, 180.0f);
  EXPECT_EQ(l0.attenuation, glm::vec3(1, 0, 0));
  EXPECT_EQ(l0.space, LightSpace::Eye);
  EXPECT_EQ(s.lights[1].diffuse, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(s.lights[1].specular, glm::vec4(0, 0, 0, 1));
}

TEST(SceneLoad, AbsentObjectKeysTakeDefaults) {
  const Scene s = parseOk("[[objects]]\n");
  ASSERT_EQ(s.objects.size(), 1u);
  const Object& o = s.objects[0];
  EXPECT_EQ(o.mesh, MeshSpec{});
  EXPECT_EQ(o.mesh.kind, MeshKind::Sphere);
  EXPECT_EQ(o.translate, glm::vec3(0));
  EXPECT_FALSE(o.rotate.has_value());
  EXPECT_EQ(o.scale, glm::vec3(1));
  EXPECT_EQ(o.front, Material{});  // Table 2.10: (0.2…, 0.8…, 0, 0, 0)
  EXPECT_EQ(o.front.diffuse, glm::vec4(0.8f, 0.8f, 0.8f, 1.0f));
  EXPECT_FALSE(o.back.has_value());
  EXPECT_FALSE(o.lights.has_value());
}

TEST(SceneLoad, EveryKeyIsRead) {
  const Scene s = parseOk(R"(
[scene]
title = "Every key"
notice = "look here"
lecture = "7.2"

[image]
width = 320
height = 200
background = [0.25, 0.5, 0.75, 0.5]

[camera]
projection = "ortho"
eye = [1.0, 2.0, 3.0]
center = [0.5, 0.25, 0.0]
up = [0.0, 0.0, 1.0]
fov_y = 30.0
ortho = [-2.0, 2.0, -1.5, 1.5]
near = -1.0
far = 50.0

[model]
ambient = [0.1, 0.2, 0.3, 0.4]
local_viewer = true
two_side = true
color_control = "separate_specular"

[render]
shade = "phong"
normalize = "rescale"
target = "reference"

[[lights]]
position = [1.0, 2.0, 3.0, 1.0]
space = "world"
ambient = [0.1, 0.1, 0.1]
diffuse = [0.9, 0.8, 0.7, 0.6]
specular = [0.5, 0.5, 0.5]
spot_direction = [0.0, -1.0, 0.0]
spot_exponent = 200.0
spot_cutoff = 120.0
attenuation = [1.0, 0.5, 0.25]

[[lights]]

[[objects]]
mesh = "torus"
sides = 12
rings = 24
inner_radius = 0.5
outer_radius = 2.0
translate = [1.0, -1.0, 0.5]
rotate = [30.0, 0.0, 1.0, 0.0]
scale = [2.0, 1.0, 0.5]
lights = [1, 0]
[objects.material]
ambient = [0.3, 0.3, 0.3]
diffuse = [0.4, 0.5, 0.6]
specular = [1.0, 1.0, 1.0]
emission = [0.1, 0.0, 0.0]
shininess = 810
[objects.back_material]
diffuse = [0.0, 0.0, 1.0]

[[objects]]
mesh = "cylinder"
slices = 7
stacks = 3
capped = true
scale = 0.5

[[objects]]
mesh = "cube"
divisions = 4

[[objects]]
mesh = "plane"
divisions = 9

[[objects]]
mesh = "sphere"
slices = 5
stacks = 6
)");
  EXPECT_EQ(s.info.title, "Every key");
  EXPECT_EQ(s.info.notice, "look here");
  EXPECT_EQ(s.info.lecture, "7.2");
  EXPECT_EQ(s.image.width, 320);
  EXPECT_EQ(s.image.height, 200);
  EXPECT_EQ(s.image.background, glm::vec4(0.25f, 0.5f, 0.75f, 0.5f));
  EXPECT_EQ(s.camera.projection, Projection::Ortho);
  EXPECT_EQ(s.camera.eye, glm::vec3(1, 2, 3));
  EXPECT_EQ(s.camera.center, glm::vec3(0.5f, 0.25f, 0.0f));
  EXPECT_EQ(s.camera.up, glm::vec3(0, 0, 1));
  EXPECT_EQ(s.camera.fovY, 30.0f);
  EXPECT_EQ(s.camera.ortho, glm::vec4(-2.0f, 2.0f, -1.5f, 1.5f));
  EXPECT_EQ(s.camera.zNear, -1.0f);  // glOrtho allows a negative near plane
  EXPECT_EQ(s.camera.zFar, 50.0f);
  EXPECT_EQ(s.model.ambient, glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  EXPECT_TRUE(s.model.localViewer);
  EXPECT_TRUE(s.model.twoSide);
  EXPECT_EQ(s.model.colorControl, ColorControl::SeparateSpecular);
  EXPECT_EQ(s.render.shade, Shade::Phong);
  EXPECT_EQ(s.render.normalize, NormalMode::Rescale);
  EXPECT_EQ(s.render.target, Target::Reference);

  ASSERT_EQ(s.lights.size(), 2u);
  const Light& l = s.lights[0];
  EXPECT_EQ(l.position, glm::vec4(1, 2, 3, 1));
  EXPECT_EQ(l.space, LightSpace::World);
  EXPECT_EQ(l.ambient, glm::vec4(0.1f, 0.1f, 0.1f, 1.0f));  // three components: alpha 1
  EXPECT_EQ(l.diffuse, glm::vec4(0.9f, 0.8f, 0.7f, 0.6f));
  EXPECT_EQ(l.specular, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  EXPECT_EQ(l.spotDirection, glm::vec3(0, -1, 0));
  EXPECT_EQ(l.spotExponent, 200.0f);  // beyond GL: allowed by target = "reference"
  EXPECT_EQ(l.spotCutoff, 120.0f);
  EXPECT_EQ(l.attenuation, glm::vec3(1.0f, 0.5f, 0.25f));

  ASSERT_EQ(s.objects.size(), 5u);
  const Object& t = s.objects[0];
  EXPECT_EQ(t.mesh.kind, MeshKind::Torus);
  EXPECT_EQ(t.mesh.sides, 12);
  EXPECT_EQ(t.mesh.rings, 24);
  EXPECT_EQ(t.mesh.innerRadius, 0.5f);
  EXPECT_EQ(t.mesh.outerRadius, 2.0f);
  EXPECT_EQ(t.translate, glm::vec3(1.0f, -1.0f, 0.5f));
  ASSERT_TRUE(t.rotate.has_value());
  EXPECT_EQ(t.rotate->angle, 30.0f);
  EXPECT_EQ(t.rotate->axis, glm::vec3(0, 1, 0));
  EXPECT_EQ(t.scale, glm::vec3(2.0f, 1.0f, 0.5f));
  ASSERT_TRUE(t.lights.has_value());
  EXPECT_EQ(*t.lights, (std::vector<int>{0, 1}));  // sorted
  EXPECT_EQ(t.front.ambient, glm::vec4(0.3f, 0.3f, 0.3f, 1.0f));
  EXPECT_EQ(t.front.diffuse, glm::vec4(0.4f, 0.5f, 0.6f, 1.0f));
  EXPECT_EQ(t.front.specular, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(t.front.emission, glm::vec4(0.1f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(t.front.shininess, 810.0f);
  ASSERT_TRUE(t.back.has_value());
  Material back;  // absent back_material keys are GL's defaults, not the front's values
  back.diffuse = glm::vec4(0, 0, 1, 1);
  EXPECT_EQ(*t.back, back);

  EXPECT_EQ(s.objects[1].mesh.kind, MeshKind::Cylinder);
  EXPECT_EQ(s.objects[1].mesh.slices, 7);
  EXPECT_EQ(s.objects[1].mesh.stacks, 3);
  EXPECT_TRUE(s.objects[1].mesh.capped);
  EXPECT_EQ(s.objects[1].scale, glm::vec3(0.5f));  // a number is a uniform scale
  EXPECT_EQ(s.objects[2].mesh.kind, MeshKind::Cube);
  EXPECT_EQ(s.objects[2].mesh.divisions, 4);
  EXPECT_EQ(s.objects[3].mesh.kind, MeshKind::Plane);
  EXPECT_EQ(s.objects[3].mesh.divisions, 9);
  EXPECT_EQ(s.objects[4].mesh.slices, 5);
  EXPECT_EQ(s.objects[4].mesh.stacks, 6);
}

TEST(SceneLoad, IntegersAreNumbers) {
  const Scene s = parseOk("[camera]\nfov_y = 60\nnear = 1\nfar = 10\n");
  EXPECT_EQ(s.camera.fovY, 60.0f);
  EXPECT_EQ(s.camera.zNear, 1.0f);
}

TEST(SceneLoad, ColoursTakeThreeOrFourComponents) {
  const Scene s = parseOk(R"(
[model]
ambient = [0.5, 0.25, 0.125]
[image]
background = [0.5, 0.25, 0.125, 0.0]
)");
  EXPECT_EQ(s.model.ambient, glm::vec4(0.5f, 0.25f, 0.125f, 1.0f));
  EXPECT_EQ(s.image.background, glm::vec4(0.5f, 0.25f, 0.125f, 0.0f));
  EXPECT_FALSE(parseScene("[model]\nambient = [0.5, 0.25]\n", "x.toml").ok());
  EXPECT_FALSE(parseScene("[model]\nambient = [1, 1, 1, 1, 1]\n", "x.toml").ok());
}

TEST(SceneLoad, GridExpandsRowMajorFromTheTop) {
  const Scene s = parseOk(R"(
[[lights]]
[[objects]]
mesh = "cube"

[[grids]]
mesh = "sphere"
slices = 12
lights = [0]
spacing = [2.0, 3.0]
center = [1.0, 0.0, -2.0]
[grids.material]
ambient = [0.7, 0.7, 0.7]
shininess = 10
[grids.columns]
diffuse = [0.0, 0.5, [1.0, 0.0, 0.0]]
[grids.rows]
shininess = [10, 90]
specular = [0.0, [0.5, 0.5, 0.5, 0.5]]
)");
  ASSERT_EQ(s.objects.size(), 1u + 2 * 3);
  EXPECT_EQ(s.objects[0].mesh.kind, MeshKind::Cube);  // [[objects]] come first
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) {
      const Object& o = s.objects[1 + static_cast<std::size_t>(r * 3 + c)];
      SCOPED_TRACE("row " + std::to_string(r) + " column " + std::to_string(c));
      EXPECT_EQ(o.mesh.kind, MeshKind::Sphere);
      EXPECT_EQ(o.mesh.slices, 12);
      ASSERT_TRUE(o.lights.has_value());
      EXPECT_EQ(*o.lights, std::vector<int>{0});
      // columns centred on x = 1 at spacing 2: -1, 1, 3; row 0 on top: y = 1.5, -1.5
      EXPECT_EQ(o.translate, glm::vec3(-1.0f + 2.0f * c, 1.5f - 3.0f * r, -2.0f));
      EXPECT_EQ(o.front.ambient, glm::vec4(0.7f, 0.7f, 0.7f, 1.0f));
      EXPECT_EQ(o.front.shininess, r == 0 ? 10.0f : 90.0f);
      const glm::vec4 diffuse = c == 0   ? glm::vec4(0, 0, 0, 1)
                                : c == 1 ? glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)
                                         : glm::vec4(1, 0, 0, 1);
      EXPECT_EQ(o.front.diffuse, diffuse);
      EXPECT_EQ(o.front.specular,
                r == 0 ? glm::vec4(0, 0, 0, 1) : glm::vec4(0.5f, 0.5f, 0.5f, 0.5f));
    }
  }
}

TEST(SceneLoad, GridCountsAndTessellationVary) {
  const Scene s = parseOk(R"(
[[grids]]
rows = 2
[grids.columns]
count = 4
slices = [4, 8, 16, 32]
)");
  ASSERT_EQ(s.objects.size(), 8u);
  EXPECT_EQ(s.objects[0].mesh.slices, 4);
  EXPECT_EQ(s.objects[7].mesh.slices, 32);
  // default spacing 2.5: four columns at -3.75, -1.25, 1.25, 3.75
  EXPECT_EQ(s.objects[0].translate, glm::vec3(-3.75f, 1.25f, 0.0f));
  EXPECT_EQ(s.objects[7].translate, glm::vec3(3.75f, -1.25f, 0.0f));
  const Scene one = parseOk("[[grids]]\n");
  EXPECT_EQ(one.objects.size(), 1u);  // rows and columns default to 1
}

TEST(SceneLoad, ReferenceTargetLiftsGlRangesAndGlRefusalsSayWhy) {
  const Scene gl =
      parseOk("[[lights]]\nspot_cutoff = 90\n[[objects]]\nmaterial = {shininess = 128}\n");
  EXPECT_TRUE(glRefusals(gl).empty());
  EXPECT_FALSE(parseScene("[[objects]]\nmaterial = { shininess = 810 }\n", "gl.toml").ok());

  const Scene s = parseOk(R"(
[render]
target = "reference"
[[lights]]
spot_exponent = 300
spot_cutoff = 135
[[objects]]
[[objects]]
back_material = { shininess = 200 }
[[objects]]
[[objects]]
material = { shininess = 810 }
)");
  const auto refusals = glRefusals(s);
  ASSERT_EQ(refusals.size(), 4u);
  EXPECT_EQ(refusals[0],
            "lights[0].spot_exponent = 300 is outside GL's range [0, 128] (GL 2.1 §2.14.1, "
            "glLight: GL_INVALID_VALUE)");
  EXPECT_EQ(refusals[1],
            "lights[0].spot_cutoff = 135 is outside GL's range [0, 90] and is not 180 (GL 2.1 "
            "§2.14.1, glLight: GL_INVALID_VALUE)");
  EXPECT_EQ(refusals[2],
            "objects[1].back_material.shininess = 200 is outside GL's range [0, 128] (GL 2.1 "
            "§2.14.1, glMaterial: GL_INVALID_VALUE)");
  EXPECT_EQ(refusals[3],
            "objects[3].material.shininess = 810 is outside GL's range [0, 128] (GL 2.1 §2.14.1, "
            "glMaterial: GL_INVALID_VALUE)");
  // A reference scene whose values GL accepts is renderable by GL too.
  EXPECT_TRUE(glRefusals(parseOk("[render]\ntarget = \"reference\"\n[[objects]]\n")).empty());
}

TEST(SceneLoad, OrthoNearMayBeNegativeButFarMustExceedIt) {
  EXPECT_TRUE(parseScene("[camera]\nprojection = \"ortho\"\nnear = -5\nfar = 5\n", "o").ok());
  EXPECT_FALSE(parseScene("[camera]\nprojection = \"ortho\"\nnear = 5\nfar = 5\n", "o").ok());
  EXPECT_FALSE(parseScene("[camera]\nnear = -5\n", "p").ok());
}

TEST(SceneLoad, LimitsAreInclusive) {
  EXPECT_TRUE(parseScene("[image]\nwidth = 16384\nheight = 4096\n", "x").ok());  // 64 Mpixels
  EXPECT_FALSE(parseScene("[image]\nwidth = 16384\nheight = 4097\n", "x").ok());
  EXPECT_TRUE(
      parseScene("[[objects]]\nmesh = \"cylinder\"\nslices = 4096\nstacks = 1\n", "x").ok());
  EXPECT_FALSE(parseScene("[[objects]]\nmesh = \"cylinder\"\nslices = 4097\n", "x").ok());
  EXPECT_FALSE(parseScene("[[objects]]\nmesh = \"cylinder\"\nstacks = 0\n", "x").ok());
  EXPECT_TRUE(parseScene("[[objects]]\nslices = 3\nstacks = 2\n", "x").ok());
  // 8 lights is GL_MAX_LIGHTS: allowed
  std::string eight;
  for (int i = 0; i < 8; ++i) eight += "[[lights]]\n";
  EXPECT_EQ(parseOk(eight).lights.size(), 8u);
  // triangles: 16 million exactly passes (plane 2000 × 2000 = 8 M, twice)
  EXPECT_TRUE(parseScene("[[grids]]\ncolumns = 2\nmesh = \"plane\"\ndivisions = 2000\n", "x").ok());
  const LoadResult over =
      parseScene("[[grids]]\ncolumns = 3\nmesh = \"plane\"\ndivisions = 2000\n", "x");
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.diagnostics[0].path, "grids[0]");
}

TEST(SceneLoad, LoadSceneReadsAFile) {
  const fs::path path = fs::path(LIGHTLAB_BINARY_DIR) / "scene_load_test-file.toml";
  {
    std::FILE* f = std::fopen(path.string().c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("[image]\nwidth = 64\n", f);
    std::fclose(f);
  }
  const LoadResult result = loadScene(path.string());
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.scene->name, "scene_load_test-file");
  EXPECT_EQ(result.scene->sourcePath, path.string());
  EXPECT_EQ(result.scene->image.width, 64);
  fs::remove(path);
}

// The gallery is written elsewhere (app/scenes); every file must load cleanly.
TEST(SceneLoad, GalleryScenesLoad) {
  const fs::path dir = fs::path(LIGHTLAB_SOURCE_DIR) / "app" / "scenes";
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".toml") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 20u) << "the gallery (docs/gallery.md) has more than 20 scenes";
  for (const fs::path& f : files) {
    const LoadResult result = loadScene(f.string());
    EXPECT_TRUE(result.ok()) << f;
    for (const Diagnostic& d : result.diagnostics) ADD_FAILURE() << d.format();
    if (result.ok()) {
      EXPECT_EQ(result.scene->name, f.stem().string());
      EXPECT_FALSE(result.scene->objects.empty()) << f << " draws nothing";
      if (result.scene->render.target == Target::GL) {
        EXPECT_TRUE(glRefusals(*result.scene).empty()) << f;
      }
    }
  }
}

// A `]` missing at the end of a line: toml++ stops where the next line starts (3:1 here);
// the diagnostic points at the end of the line that lacks it, with the key's path.
TEST(SceneLoad, MissingBracketIsReportedWhereItIsMissingWithTheKeyPath) {
  const char* text =
      "[[lights]]\n"
      "diffuse = [1.0, 0.5, 0.25\n"
      "specular = [1.0, 1.0, 1.0]\n";
  const LoadResult r = parseScene(text, "x.toml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 1u);
  const Diagnostic& d = r.diagnostics[0];
  EXPECT_EQ(d.line, 2);
  EXPECT_EQ(d.column, 26);  // just after "0.25"
  EXPECT_EQ(d.path, "lights[0].diffuse");
  EXPECT_NE(d.message.find("missing ']': the array opened at 2:11 is not closed"),
            std::string::npos)
      << d.message;

  // The second light of an array of tables, under a comment, with a table in between.
  const char* second =
      "[[lights]]\n"
      "[[lights]]\n"
      "position = [0.0, 1.0, 2.0, 1.0  # where\n"
      "[[objects]]\n";
  const LoadResult r2 = parseScene(second, "x.toml");
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(r2.diagnostics[0].line, 3);
  EXPECT_EQ(r2.diagnostics[0].column, 31);
  EXPECT_EQ(r2.diagnostics[0].path, "lights[1].position");

  // A table header without its `]`.
  const LoadResult r3 = parseScene("[[lights]]\n[objects.material\nshininess = 3\n", "x.toml");
  ASSERT_FALSE(r3.ok());
  EXPECT_EQ(r3.diagnostics[0].line, 2);
  EXPECT_NE(
      r3.diagnostics[0].message.find("missing ']' closing the table header '[objects.material'"),
      std::string::npos)
      << r3.diagnostics[0].message;
}

// An array that goes on over lines is TOML; an error inside it is not a missing `]`.
TEST(SceneLoad, MultiLineArrayErrorIsNotAMissingBracket) {
  const LoadResult r = parseScene("[[lights]]\ndiffuse = [\n  1.0, x,\n]\n", "x.toml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics[0].message.find("missing ']'"), std::string::npos)
      << r.diagnostics[0].message;
  EXPECT_EQ(r.diagnostics[0].line, 3);
  EXPECT_TRUE(parseScene("[[lights]]\ndiffuse = [\n  1.0, 1.0,\n  1.0,\n]\n", "x.toml").ok());
}

}  // namespace
}  // namespace lightlab::scene
