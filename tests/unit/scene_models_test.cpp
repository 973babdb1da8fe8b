// The scene keys of the lecture's models (docs/scene-format.md, reference/models.h):
// specular_model, roughness, refractive_index (objects, grids, [render] default),
// attenuation_model (lights, [render] default), spot_model (lights). Defaults, inheritance,
// grid axes, GL's refusals and the diagnostics.
#include "scene/load.h"

#include <gtest/gtest.h>

namespace lightlab::scene {
namespace {

Scene parseOk(std::string_view text) {
  const LoadResult result = parseScene(text, "models.toml");
  for (const Diagnostic& d : result.diagnostics) ADD_FAILURE() << d.format();
  EXPECT_TRUE(result.ok());
  return result.scene.value_or(Scene{});
}

// The one diagnostic a bad file must produce, formatted (file:line:col: error: path: message).
std::string onlyError(std::string_view text) {
  const LoadResult result = parseScene(text, "models.toml");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.size(), 1u);
  if (result.diagnostics.empty()) return "";
  const Diagnostic& d = result.diagnostics.front();
  return d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.path +
         ": " + d.message;
}

// Values written as decimals compare with the same literal as float: one rounding each, so
// EXPECT_EQ is exact (as scene_load_test).

TEST(SceneModels, DefaultsAreGlsModels) {
  const Scene s = parseOk("[[lights]]\nposition = [0, 0, 2, 1]\n[[objects]]\n");
  EXPECT_EQ(s.render.specularModel, SpecularModel::Blinn);
  EXPECT_EQ(s.render.attenuationModel, AttenuationModel::GL);
  EXPECT_FALSE(s.lights[0].attenuationModel.has_value());
  EXPECT_EQ(s.lights[0].spotModel, SpotModel::GL);
  EXPECT_FALSE(s.objects[0].specularModel.has_value());
  EXPECT_EQ(s.objects[0].roughness, 0.3f);
  EXPECT_EQ(s.objects[0].refractiveIndex, 1.5f);
  EXPECT_EQ(s.specularModelOf(0), SpecularModel::Blinn);
  EXPECT_EQ(s.attenuationModelOf(0), AttenuationModel::GL);
  EXPECT_TRUE(glRefusals(s).empty());
}

TEST(SceneModels, EveryKeyIsReadAndRenderGivesTheDefaults) {
  const Scene s = parseOk(R"(
[render]
target = "reference"
specular_model = "phong"
attenuation_model = "observer"
[[lights]]
position = [0, 0, 2, 1]          # inherits observer
[[lights]]
position = [1, 0, 2, 1]
attenuation_model = "clamped"
attenuation = [0.25, 0.4, 0.4]
[[lights]]
position = [0, 0, 1, 0]          # directional: no distance, GL's factor 1
spot_model = "warn"
spot_cutoff = 180
spot_exponent = 300
[[objects]]
specular_model = "torrance-sparrow"
roughness = 0.2
refractive_index = 1.8
[[objects]]
[[objects]]
specular_model = "blinn"
)");
  EXPECT_EQ(s.render.specularModel, SpecularModel::Phong);
  EXPECT_EQ(s.render.attenuationModel, AttenuationModel::Observer);
  EXPECT_EQ(s.attenuationModelOf(0), AttenuationModel::Observer);
  EXPECT_EQ(s.lights[1].attenuationModel, AttenuationModel::Clamped);
  EXPECT_EQ(s.attenuationModelOf(1), AttenuationModel::Clamped);
  EXPECT_EQ(s.lights[1].attenuation, glm::vec3(0.25f, 0.4f, 0.4f));
  EXPECT_EQ(s.attenuationModelOf(2), AttenuationModel::GL);
  EXPECT_EQ(s.lights[2].spotModel, SpotModel::Warn);
  EXPECT_EQ(s.lights[2].spotExponent, 300.0f);
  EXPECT_EQ(s.specularModelOf(0), SpecularModel::TorranceSparrow);
  EXPECT_EQ(s.objects[0].roughness, 0.2f);
  EXPECT_EQ(s.objects[0].refractiveIndex, 1.8f);
  EXPECT_EQ(s.specularModelOf(1), SpecularModel::Phong);  // from [render]
  EXPECT_EQ(s.specularModelOf(2), SpecularModel::Blinn);
}

TEST(SceneModels, GridsVaryTheModelAndItsParameters) {
  const Scene s = parseOk(R"(
[render]
target = "reference"
[[grids]]
refractive_index = 2.0
[grids.columns]
roughness = [0.5, 0.13]
shininess = [5.17, 115.06]
[grids.rows]
specular_model = ["torrance-sparrow", "blinn"]
)");
  ASSERT_EQ(s.objects.size(), 4u);  // row-major, row 0 at the top
  EXPECT_EQ(s.specularModelOf(0), SpecularModel::TorranceSparrow);
  EXPECT_EQ(s.specularModelOf(1), SpecularModel::TorranceSparrow);
  EXPECT_EQ(s.specularModelOf(2), SpecularModel::Blinn);
  EXPECT_EQ(s.objects[1].roughness, 0.13f);
  EXPECT_EQ(s.objects[2].roughness, 0.5f);
  EXPECT_EQ(s.objects[3].front.shininess, 115.06f);
  for (const Object& o : s.objects) EXPECT_EQ(o.refractiveIndex, 2.0f);
  EXPECT_EQ(glRefusals(s).size(), 2u);  // the two Torrance–Sparrow cells
}

TEST(SceneModels, GlRefusesTheLecturesModelsAndSaysWhatItGivesInstead) {
  const Scene s = parseOk(R"(
[render]
target = "reference"
attenuation_model = "inverse-square"
[[lights]]
position = [0, 0, 2, 1]
[[lights]]
position = [0, 0, 2, 1]
attenuation_model = "gl"
attenuation = [1, 0, 1]
[[lights]]
position = [0, 0, 2, 1]
spot_model = "warn"
spot_exponent = 8
[[objects]]
specular_model = "phong"
material = { shininess = 270 }
)");
  const auto r = glRefusals(s);
  ASSERT_EQ(r.size(), 5u);  // lights 0 and 2 inherit [render]'s model; light 1 says "gl"
  EXPECT_EQ(r[0],
            "lights[0].attenuation_model = \"inverse-square\" (from [render]) is the lecture's "
            "1/d²; GL evaluates only 1/(k0 + k1·d + k2·d²) (eq. 2.4, GL 2.1 §2.14.1), which "
            "gives the same with attenuation = [0, 0, 1]");
  EXPECT_EQ(r[1].rfind("lights[2].attenuation_model = \"inverse-square\" (from [render])", 0), 0u);
  EXPECT_EQ(r[2],
            "lights[2].spot_model = \"warn\" with spot_cutoff = 180 and spot_exponent = 8: GL "
            "ignores the exponent when the cutoff is 180 (GL 2.1 §2.14.1); spot_cutoff = 90 gives "
            "GL the same factor");
  EXPECT_EQ(r[3],
            "objects[0].material.shininess = 270 is outside GL's range [0, 128] (GL 2.1 §2.14.1, "
            "glMaterial: GL_INVALID_VALUE)");
  EXPECT_EQ(r[4],
            "objects[0].specular_model = \"phong\" is the lecture's Phong term cos^n(R, V); GL's "
            "specular term is Blinn's (N·H)^n only (GL 2.1 §2.14.1); (N·H)^(4n) approximates it "
            "when the light is near the viewer");
  // Each model GL lacks is refused by name.
  for (const char* model : {"clamped", "observer"}) {
    const Scene a = parseOk(std::string("[render]\ntarget = \"reference\"\n[[lights]]\nposition "
                                        "= [0, 0, 2, 1]\nattenuation_model = \"") +
                            model + "\"\n[[objects]]\n");
    ASSERT_EQ(glRefusals(a).size(), 1u) << model;
    EXPECT_NE(glRefusals(a)[0].find(model), std::string::npos);
  }
  const Scene t = parseOk(
      "[render]\ntarget = \"reference\"\nspecular_model = \"torrance-sparrow\"\n[[objects]]\n");
  ASSERT_EQ(glRefusals(t).size(), 1u);
  EXPECT_EQ(glRefusals(t)[0].rfind("objects[0].specular_model = \"torrance-sparrow\" (from "
                                   "[render]) is the Torrance–Sparrow term",
                                   0),
            0u);
}

TEST(SceneModels, WarnInsideACutoffIsGlsSpot) {
  // GL's spot exponent is Warn's concentration: with a cone GL renders a Warn light as is.
  const Scene s = parseOk(R"(
[[lights]]
position = [0, 0, 2, 1]
spot_model = "warn"
spot_cutoff = 90
spot_exponent = 32
[[objects]]
)");
  EXPECT_EQ(s.lights[0].spotModel, SpotModel::Warn);
  EXPECT_TRUE(glRefusals(s).empty());
  // A Warn light without a cone and with c = 0 is a plain point light: GL's too.
  EXPECT_TRUE(glRefusals(parseOk("[[lights]]\nspot_model = \"warn\"\n[[objects]]\n")).empty());
}

TEST(SceneModels, AGlSceneNeedsTargetReferenceForThem) {
  EXPECT_EQ(onlyError("[[objects]]\nspecular_model = \"phong\"\n"),
            "models.toml:2:18: objects[0].specular_model: \"phong\" is the lecture's Phong term "
            "cos^n(R, V); GL's specular term is Blinn's (N·H)^n only (GL 2.1 §2.14.1); "
            "(N·H)^(4n) approximates it when the light is near the viewer (target = "
            "\"reference\" allows it)");
  EXPECT_EQ(onlyError("[render]\nattenuation_model = \"clamped\"\n"),
            "models.toml:2:21: render.attenuation_model: \"clamped\" is the lecture's min(1/(c1 "
            "+ c2·d + c3·d²), 1); GL's 1/(k0 + k1·d + k2·d²) has no min (eq. 2.4, GL 2.1 "
            "§2.14.1): the same wherever k0 + k1·d + k2·d² ≥ 1 (target = \"reference\" allows "
            "it)");
  EXPECT_EQ(onlyError("[[lights]]\nposition = [0, 0, 1, 1]\nattenuation_model = \"observer\"\n")
                .substr(0, 56),
            "models.toml:3:21: lights[0].attenuation_model: \"observer");
  EXPECT_EQ(onlyError("[[lights]]\nspot_model = \"warn\"\nspot_exponent = 4\n"),
            "models.toml:2:14: lights[0].spot_model: \"warn\" with spot_cutoff 180: Warn's cos^c "
            "fall-off covers the half-space in front of the source, but GL ignores spot_exponent "
            "when spot_cutoff is 180 (GL 2.1 §2.14.1); spot_cutoff = 90 gives GL the same factor "
            "(target = \"reference\" allows it)");
  EXPECT_EQ(
      onlyError("[[grids]]\n[grids.rows]\nspecular_model = [\"blinn\", \"phong\"]\n").substr(0, 64),
      "models.toml:3:28: grids[0].rows.specular_model[1]: \"phong\" is th");
  // GL's own models are fine in a GL scene.
  parseOk(
      "[render]\nspecular_model = \"blinn\"\nattenuation_model = \"gl\"\n[[lights]]\n"
      "position = [0, 0, 1, 1]\nattenuation_model = \"gl\"\nspot_model = \"gl\"\n[[objects]]\n"
      "specular_model = \"blinn\"\nroughness = 0.5\n");
}

TEST(SceneModels, Diagnostics) {
  const std::string ref = "[render]\ntarget = \"reference\"\n";
  EXPECT_EQ(onlyError(ref + "[[objects]]\nspecular_model = \"cook-torrance\"\n"),
            "models.toml:4:18: objects[0].specular_model: unknown value \"cook-torrance\" "
            "(allowed: \"blinn\", \"phong\", \"torrance-sparrow\")");
  EXPECT_EQ(onlyError(ref + "[[objects]]\nroughness = 0\n"),
            "models.toml:4:13: objects[0].roughness: roughness 0 must be > 0 (Beckmann's RMS "
            "slope m)");
  EXPECT_EQ(onlyError(ref + "[[objects]]\nrefractive_index = 1\n"),
            "models.toml:4:20: objects[0].refractive_index: refractive_index 1 must be > 1 "
            "(Fresnel's η of a dielectric)");
  EXPECT_EQ(onlyError(ref + "[[lights]]\nattenuation_model = \"inverse-square\"\n"),
            "models.toml:4:21: lights[0].attenuation_model: attenuation_model \"inverse-square\" "
            "needs a positional light (w != 0): a directional light has no distance (its "
            "attenuation is 1, GL 2.1 §2.14.1)");
  EXPECT_EQ(onlyError(ref + "[[lights]]\nposition = [0, 0, 1, 1]\nattenuation_model = "
                            "\"inverse-square\"\nattenuation = [1, 0, 1]\n"),
            "models.toml:6:15: lights[0].attenuation: the coefficients are not used by "
            "attenuation_model \"inverse-square\" (1/d²)");
  EXPECT_EQ(onlyError(ref + "attenuation_model = \"observer\"\n[[lights]]\nposition = [0, 0, 1, "
                            "1]\nattenuation = [1, 0, 1]\n"),
            "models.toml:6:15: lights[0].attenuation: the coefficients are not used by "
            "attenuation_model \"observer\" (from [render]) (1/(d0 + d))");
  EXPECT_EQ(onlyError(ref + "[[lights]]\nspot_model = \"flaps\"\n"),
            "models.toml:4:14: lights[0].spot_model: unknown value \"flaps\" (allowed: \"gl\", "
            "\"warn\")");
  EXPECT_EQ(onlyError(ref + "[[objects]]\nspecular_modle = \"phong\"\n"),
            "models.toml:4:1: objects[0].specular_modle: unknown key 'specular_modle' (did you "
            "mean 'specular_model'?)");
  EXPECT_EQ(onlyError(ref + "[[grids]]\n[grids.columns]\nspecular_model = [\"phong\", 3]\n"),
            "models.toml:5:28: grids[0].columns.specular_model[1]: expected a string, got an "
            "integer");
  EXPECT_EQ(onlyError(ref + "[[grids]]\n[grids.columns]\nroughness = [0.5, -1]\n"),
            "models.toml:5:19: grids[0].columns.roughness[1]: roughness -1 must be > 0 "
            "(Beckmann's RMS slope m)");
}

TEST(SceneModels, WattFullGridRendersBeyond128WithTargetReference) {
  const Scene s = parseOk(R"(
[render]
target = "reference"
shade = "phong"
[[grids]]
[grids.rows]
shininess = [10, 270, 810]
)");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[2].front.shininess, 810.0f);
  EXPECT_EQ(glRefusals(s).size(), 2u);  // 270 and 810
}

}  // namespace
}  // namespace lightlab::scene
