// The stability suite's cases (docs/stability.md): small scenes with a set of eye-space probe
// points, each placed where GL's lighting is stiff (a large condition number: the specular and
// spot powers near their peaks, n·L near 0, the cone's edge, the clamp, the half vector when L ≈
// −V, a light touching the surface, geometry far from the origin, extreme attenuation) or at the
// extremes the specification names (magnitudes 2^32 and 2^10, denormals, tiny w, zero normals,
// 0⁰ = 1, cutoffs 0, 90 and 180, eight lights, degenerate triangles, the eye plane, and values
// GL must refuse with GL_INVALID_VALUE).
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lightlab::verify::stability {

inline constexpr std::uint64_t kDefaultSeed = 20240613u;

enum class Family { Stiff, Extreme };
const char* familyName(Family f);

struct Probe {
  glm::vec3 position{0.0f, 0.0f, -3.0f};  // object space: eye space when the modelview is I
  glm::vec3 normal{0.0f, 0.0f, 1.0f};     // likewise (the case's modelviews are translations)
  bool back = false;  // the back colour of two-sided lighting (probe level; feedback: front)
  std::string label;  // what the probe stands for, e.g. "n·L = +2^-12"
};

// A value GL must refuse (§2.14.1, Table 2.10 ranges; GL_INVALID_VALUE): the case's scene with
// one parameter out of range. The suite draws the valid scene, then the invalid one (expecting
// GL_INVALID_VALUE from `call`), then the valid one again: the colour must not change, since a
// refused call leaves the state as it was (§2.5).
struct Refusal {
  scene::Scene invalid;
  std::string call;   // e.g. "glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS"
  std::string value;  // what is refused, e.g. "shininess 128.00002 (the float after 128)"
};

struct Case {
  std::string name;
  Family family = Family::Stiff;
  std::string what;  // one line: the regime the case stresses
  std::string spec;  // what the specification requires there
  // Non-empty: the specification names no value here (division by zero, normalizing a zero
  // vector, NaN or infinite inputs: §2.1.1 "unspecified"); GL must only not terminate.
  std::string undefinedWhy;
  scene::Scene scene;             // one object (objects[0]); lights in eye space
  glm::mat4 eyeFromObject{1.0f};  // the feedback level's modelview: I, or a translation
  std::vector<Probe> probes;
  std::vector<std::uint32_t> triangles;  // the feedback mesh's indices (none: points only)
  // Drawn first in the same context: state the case's own calls leave alone (e.g. a spot
  // exponent GL keeps while the cutoff becomes 180).
  std::optional<scene::Scene> prelude;
  std::optional<Refusal> refusal;
  bool feedbackLevel = true;
};

// Every case, in a fixed order; `seed` draws the extra random probes each case adds in its own
// regime (the same seed gives the same probes; a case's probes do not depend on the others').
std::vector<Case> stabilityCases(std::uint64_t seed = kDefaultSeed);

// The cases that concern a scene whose LightingKey is `key`: those whose own key needs nothing
// the scene's lacks (a spot case for a scene with a spot, a two-sided case for a two-sided
// scene…). For compare and conform to show beside each scene.
std::vector<std::string> stabilityCasesFor(const scene::LightingKey& key);

// The features of a key as short names ("positional", "spot", "attenuated", "local-viewer",
// "two-side", "separate-specular", "normalize", "rescale", "specular").
std::vector<std::string> keyFeatures(const scene::LightingKey& key);

}  // namespace lightlab::verify::stability
