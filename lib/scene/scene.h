// Scene value types: what a scene file says, with GL's defaults where a key is absent
// (OpenGL 2.1 specification, Table 2.10 / 6.x state tables).
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::scene {

inline constexpr int kMaxLights = 8;  // GL_MAX_LIGHTS is at least 8 (§2.14.1); lightlab uses 8

struct ImageSettings {
  int width = 512;
  int height = 512;
  glm::vec4 background{0.0f, 0.0f, 0.0f, 1.0f};
};

enum class Projection { Perspective, Ortho };

struct Camera {
  Projection projection = Projection::Perspective;
  glm::vec3 eye{0.0f, 0.0f, 5.0f};
  glm::vec3 center{0.0f, 0.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovY = 45.0f;                         // degrees, vertical (perspective)
  glm::vec4 ortho{-3.0f, 3.0f, -3.0f, 3.0f};  // left, right, bottom, top (ortho)
  float zNear = 0.1f;
  float zFar = 100.0f;
};

enum class ColorControl { Single, SeparateSpecular };

// glLightModel state; defaults of Table 6.? (GL 2.1): ambient (0.2,0.2,0.2,1).
struct LightModel {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  bool localViewer = false;
  bool twoSide = false;
  ColorControl colorControl = ColorControl::Single;
};

enum class Shade { Flat, Smooth, Phong };  // Phong: reference, or GL through probe points
enum class NormalMode { None, Rescale, Normalize };
enum class Target { GL, Reference };  // Reference: GL's ranges lifted; GL refuses the scene

// The lecture's models beyond GL (reference/models.h, docs/models.md). Every value but the
// first of each makes a scene reference-only (glRefusals), except SpotModel::Warn, which is
// GL's own spot factor.
enum class SpecularModel {
  Blinn,            // GL's (N·H)^n (§2.14.1)
  Phong,            // the lecture's cos^n(R, V) (7.2)
  TorranceSparrow,  // microfacets: roughness, Fresnel, masking (7.4)
};
enum class AttenuationModel {
  GL,             // 1/(k0 + k1·d + k2·d²) (eq. 2.4), no clamp
  InverseSquare,  // 1/d² (7.2: "mauvais rendu")
  Clamped,        // min(1/(c1 + c2·d + c3·d²), 1), c = the light's attenuation (7.2)
  Observer,       // 1/(d0 + d), d0 the point's distance to the observer (7.2)
};
enum class SpotModel {
  GL,    // GL's spot: (max(−VP·ŝ, 0))^e inside the cutoff cone, 1 when the cutoff is 180
  Warn,  // Warn's directed source (7.4): cos^c of the angle from the axis, c = spot_exponent
};

struct RenderSettings {
  Shade shade = Shade::Smooth;
  NormalMode normalize = NormalMode::None;
  Target target = Target::GL;
  // Scene-wide defaults of the per-object / per-light model keys.
  SpecularModel specularModel = SpecularModel::Blinn;
  AttenuationModel attenuationModel = AttenuationModel::GL;  // positional lights only
};

enum class LightSpace { Eye, World };

struct Light {
  glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};  // homogeneous; w = 0: directional
  LightSpace space = LightSpace::Eye;          // World: glLightfv after the view matrix
  glm::vec4 ambient{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 diffuse{0.0f, 0.0f, 0.0f, 1.0f};   // light 0: (1,1,1,1), set by defaultLight(0)
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};  // likewise
  glm::vec3 spotDirection{0.0f, 0.0f, -1.0f};
  float spotExponent = 0.0f;
  float spotCutoff = 180.0f;                // 180: no spot (§2.14.1)
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // k0, k1, k2
  // The lecture's models (reference/models.h). Absent: [render] attenuation_model.
  std::optional<AttenuationModel> attenuationModel;
  SpotModel spotModel = SpotModel::GL;

  bool isDirectional() const { return position.w == 0.0f; }
  bool isSpot() const { return spotCutoff != 180.0f; }
  bool isAttenuated() const {
    return !isDirectional() && attenuation != glm::vec3(1.0f, 0.0f, 0.0f);
  }
};

// GL's initial state for GL_LIGHTi (Table 2.10): only light 0 has white diffuse and specular.
Light defaultLight(int index);

// glMaterial state, GL defaults (Table 2.10).
struct Material {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  glm::vec4 diffuse{0.8f, 0.8f, 0.8f, 1.0f};
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 emission{0.0f, 0.0f, 0.0f, 1.0f};
  float shininess = 0.0f;

  bool operator==(const Material&) const = default;
};

enum class MeshKind { Sphere, Torus, Plane, Cube, Cylinder };
// The scene file's name of a mesh kind ("sphere", …).
constexpr const char* meshKindName(MeshKind kind) {
  switch (kind) {
    case MeshKind::Sphere:
      return "sphere";
    case MeshKind::Torus:
      return "torus";
    case MeshKind::Plane:
      return "plane";
    case MeshKind::Cube:
      return "cube";
    case MeshKind::Cylinder:
      break;
  }
  return "cylinder";
}

struct MeshSpec {
  MeshKind kind = MeshKind::Sphere;
  int slices = 32;            // sphere, cylinder
  int stacks = 16;            // sphere, cylinder
  int sides = 16;             // torus: around the tube
  int rings = 32;             // torus: around the z axis
  float innerRadius = 0.25f;  // torus: radius of the tube
  float outerRadius = 1.0f;   // torus: distance from the axis to the tube's centre
  int divisions = 1;          // plane, cube: quads per edge
  bool capped = false;        // cylinder

  bool operator==(const MeshSpec&) const = default;
};

struct Rotation {
  float angle = 0.0f;  // degrees, glRotatef order
  glm::vec3 axis{0.0f, 0.0f, 1.0f};
};

struct Object {
  MeshSpec mesh;
  glm::vec3 translate{0.0f};
  std::optional<Rotation> rotate;
  glm::vec3 scale{1.0f};
  Material front;
  std::optional<Material> back;  // absent: the front material lights back faces too
  // Which lights are on while this object is drawn (indices into Scene::lights); absent: all.
  std::optional<std::vector<int>> lights;
  // The lecture's specular models (reference/models.h). Absent: [render] specular_model.
  std::optional<SpecularModel> specularModel;
  float roughness = 0.3f;        // torrance-sparrow: Beckmann RMS slope m, > 0
  float refractiveIndex = 1.5f;  // torrance-sparrow: Fresnel's η (dielectric), > 1
};

// What a scene needs, in the spirit of Mesa's fixed-function state key: only the bits that
// change which terms the lighting equation has.
struct LightKey {
  bool enabled = false;
  bool positional = false;  // w != 0: per-vertex VP, distance
  bool spot = false;        // cutoff != 180
  bool attenuated = false;  // positional and attenuation != (1,0,0)
  bool operator==(const LightKey&) const = default;
};

// The per-light bits from the values GL holds, as Mesa's make_state_key derives them from its
// stored state: positional iff w != 0, spot iff cutoff != 180, attenuated iff positional and
// k != (1, 0, 0). The one rule: Scene::key applies it to the scene's lights, and the reference
// to a setup's eye-space lights (setups built by hand; its generic path, which decides at run
// time). The GL driver decides what to issue apart from it (tests/gl/gl_key_agreement_test.cpp).
template <class T>
constexpr LightKey lightKey(const T& w, const T& cutoff, const glm::vec<3, T>& attenuation) {
  LightKey k;
  k.enabled = true;
  k.positional = w != T(0);
  k.spot = cutoff != T(180);
  k.attenuated =
      k.positional && (attenuation.x != T(1) || attenuation.y != T(0) || attenuation.z != T(0));
  return k;
}

struct LightingKey {
  std::array<LightKey, kMaxLights> lights{};
  int lightCount = 0;  // lights enabled somewhere in the scene
  bool localViewer = false;
  bool twoSide = false;
  bool separateSpecular = false;
  bool normalize = false;
  bool rescale = false;
  bool specular = false;  // some material's and some light's specular are both non-zero
  bool operator==(const LightingKey&) const = default;
};

struct SceneInfo {
  std::string title;    // one line
  std::string notice;   // what the viewer should notice
  std::string lecture;  // lecture section, e.g. "7.2"
};

struct Scene {
  std::string name;        // file stem
  std::string sourcePath;  // where it was loaded from (empty when built in code)
  SceneInfo info;
  ImageSettings image;
  Camera camera;
  LightModel model;
  RenderSettings render;
  std::vector<Light> lights;  // GL_LIGHT0 … in order
  std::vector<Object> objects;

  LightingKey key() const;  // union over the objects
  LightingKey key(std::size_t objectIndex) const;

  // The model each object / light uses: its own key, else [render]'s. A directional light
  // has no distance and always uses GL's (its attenuation is 1, §2.14.1).
  SpecularModel specularModelOf(std::size_t objectIndex) const {
    const Object& o = objects.at(objectIndex);
    return o.specularModel.value_or(render.specularModel);
  }
  AttenuationModel attenuationModelOf(std::size_t lightIndex) const {
    const Light& l = lights.at(lightIndex);
    if (l.isDirectional()) return AttenuationModel::GL;
    return l.attenuationModel.value_or(render.attenuationModel);
  }
};

}  // namespace lightlab::scene
