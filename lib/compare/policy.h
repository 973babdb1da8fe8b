// The tolerance policy (docs/tolerance.md): every threshold is a sum of named parts, each
// derived, printed with every result. Nothing here is tuned to make a scene pass.
#pragma once

#include "compare/compare.h"
#include "scene/scene.h"

namespace lightlab::compare {

// What a scene asks of the lighting equation, for the conditioning of GL's allowance.
struct EquationProfile {
  float maxShininess = 0;     // largest shininess of a material with specular on a lit object
  float maxSpotExponent = 0;  // largest spot exponent of an enabled spot light
  bool specular = false;
  bool spot = false;
  bool attenuation = false;
  int lights = 0;
};
EquationProfile profileOf(const scene::Scene& scene);

// GL 2.1 §2.1.1 asks for results "accurate to about 1 part in 10^5": the allowance of one
// colour value of magnitude ≤ 1 is 1e-5 times the condition of the equation (docs/tolerance.md).
double glAllowance(const EquationProfile& p);

// Raster level, RGBA32F: GL's float pixels against the reference's float pixels.
Tolerance rasterFloatTolerance(const EquationProfile& p);
// Raster level, RGBA8: levels of 1/255.
Tolerance raster8Tolerance(const EquationProfile& p);
// Vertex level (feedback): lit vertex colours, no rasterization.
Tolerance vertexTolerance(const EquationProfile& p);
// Probe level: GL's equation per pixel against the reference's equation at the same inputs.
Tolerance probeTolerance(const EquationProfile& p);

}  // namespace lightlab::compare
