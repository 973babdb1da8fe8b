// GL's ranges for the lighting parameters a scene sets: the one place they are written. The
// loader refuses a value outside them (unless target = "reference"), glRefusals lists them,
// and the editor and the window's widgets clamp to them.
//
// OpenGL 2.1 specification, §2.14.1 and Table 2.10 (the glMaterial and glLight parameters):
// GL_SHININESS in [0, 128], GL_SPOT_EXPONENT in [0, 128], GL_SPOT_CUTOFF in [0, 90] or exactly
// 180 (no spot), GL_CONSTANT/LINEAR/QUADRATIC_ATTENUATION >= 0; a value outside them raises
// GL_INVALID_VALUE and leaves the state as it was (§2.5). The ranges are closed: 128, 90 and
// -0.0 are accepted. A NaN shininess, exponent or cutoff is outside its range; for the
// attenuation GL's rule is "negative", which NaN is not.
#pragma once

#include <algorithm>

namespace lightlab::scene {

// The rule cited by every message about these ranges.
inline constexpr const char* kGlRangeRule = "GL 2.1 §2.14.1";

inline constexpr float kGlMaxShininess = 128.0f;     // glMaterial GL_SHININESS: [0, 128]
inline constexpr float kGlMaxSpotExponent = 128.0f;  // glLight GL_SPOT_EXPONENT: [0, 128]
inline constexpr float kGlMaxSpotCutoff = 90.0f;     // glLight GL_SPOT_CUTOFF: [0, 90] …
inline constexpr float kGlNoSpotCutoff = 180.0f;     // … or exactly 180: no spot
// target = "reference" lifts GL's ranges but keeps what the lighting equation needs: every
// value >= 0, a cutoff in [0, 180] (a cone of any width up to the half-space and beyond).
inline constexpr float kReferenceMaxSpotCutoff = 180.0f;

// The ranges as the messages write them.
inline constexpr const char* kGlShininessRange = "[0, 128]";
inline constexpr const char* kGlSpotExponentRange = "[0, 128]";
inline constexpr const char* kGlSpotCutoffRange = "[0, 90] and is not 180";

// Whether GL accepts the value (no GL_INVALID_VALUE).
constexpr bool glAcceptsShininess(float v) { return v >= 0.0f && v <= kGlMaxShininess; }
constexpr bool glAcceptsSpotExponent(float v) { return v >= 0.0f && v <= kGlMaxSpotExponent; }
constexpr bool glAcceptsSpotCutoff(float v) {
  return (v >= 0.0f && v <= kGlMaxSpotCutoff) || v == kGlNoSpotCutoff;
}
constexpr bool glAcceptsAttenuation(float k) { return !(k < 0.0f); }  // each of k0, k1, k2

// The nearest value GL accepts, for editors (NaN is the caller's to refuse: it stays NaN).
inline float clampShininess(float v) { return std::clamp(v, 0.0f, kGlMaxShininess); }
inline float clampSpotExponent(float v) { return std::clamp(v, 0.0f, kGlMaxSpotExponent); }
// Above 90 a cutoff becomes 180, "no spot": GL accepts nothing between.
inline float clampSpotCutoff(float v) {
  return v > kGlMaxSpotCutoff ? kGlNoSpotCutoff : std::max(v, 0.0f);
}
inline float clampAttenuation(float k) { return std::max(k, 0.0f); }

}  // namespace lightlab::scene
