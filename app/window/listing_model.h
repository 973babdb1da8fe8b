// The window's GL call listing as a model, without ImGui: each line of a trace with the
// numeric literals of its state calls bound to the scene value they come from (so that
// dragging one edits the scene through the SceneEditor, as in Nate Robins' tutors), and the
// notes shown beside the calls a person would not write (glLoadMatrixf: the glFrustum /
// glOrtho / gluLookAt / glTranslatef / glRotatef / glScalef it equals).
#pragma once

#include "gl/call_trace.h"
#include "scene/edit.h"
#include "scene/scene.h"

#include <cstddef>
#include <string>
#include <vector>

namespace lightlab::window {

enum class LiteralTarget {
  LightColor,     // glLightfv(GL_LIGHTi, GL_AMBIENT / GL_DIFFUSE / GL_SPECULAR)
  LightPosition,  // glLightfv(GL_LIGHTi, GL_POSITION)
  SpotDirection,  // glLightfv(GL_LIGHTi, GL_SPOT_DIRECTION)
  SpotExponent,   // glLightf(GL_LIGHTi, GL_SPOT_EXPONENT)
  SpotCutoff,     // glLightf(GL_LIGHTi, GL_SPOT_CUTOFF)
  Attenuation,    // glLightf(GL_LIGHTi, GL_CONSTANT / LINEAR / QUADRATIC_ATTENUATION)
  MaterialColor,  // glMaterialfv(face, GL_AMBIENT / GL_DIFFUSE / GL_SPECULAR / GL_EMISSION)
  Shininess,      // glMaterialf(face, GL_SHININESS)
  ModelAmbient,   // glLightModelfv(GL_LIGHT_MODEL_AMBIENT)
  Background,     // glClearColor
};

struct Literal {
  std::size_t begin = 0, end = 0;  // the characters of the line it occupies
  float value = 0;                 // as the call passed it
  LiteralTarget target = LiteralTarget::LightColor;
  int component = 0;  // x y z w / r g b a; for Attenuation: k0 k1 k2
  int light = -1;
  scene::LightColor lightColor = scene::LightColor::Ambient;
  scene::MaterialColor materialColor = scene::MaterialColor::Ambient;
  // The objects drawn while this call's value is GL's (front and back material).
  std::vector<int> frontObjects, backObjects;
  std::string key;  // stable across renders (a widget id): "L0.diffuse.1", "M2|.shininess"
};

struct ListingLine {
  std::string text;               // the call as the listing shows it
  std::vector<Literal> literals;  // the draggable ones, left to right
  std::string note;               // shown under the call (empty: none)
};

// The lines of `trace` (one a call, in order), `scene` being the scene it drew.
std::vector<ListingLine> listingModel(const gl::CallTrace& trace, const scene::Scene& scene);

// Sets the literal's value to `value` through the editor (the other components keep the
// editor's current values). Returns whether the scene changed.
bool applyLiteral(scene::SceneEditor& editor, const Literal& literal, float value);

// How much one pixel of horizontal drag changes the literal.
float dragStep(const Literal& literal);

// The listing's note on the camera: why the matrices are loaded whole.
inline constexpr const char* kMatrixNote =
    "The driver loads each matrix whole (glLoadMatrixf) so that GL and the reference use the "
    "same float matrices; the calls a person writes are given under each one.";

}  // namespace lightlab::window
