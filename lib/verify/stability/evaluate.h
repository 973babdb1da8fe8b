// The CPU side of a stability case: per probe the truth (the reference in __float128 on GL's
// inputs), the bounds (float's rounding, double's, and the specification's 10⁻⁵ per operation,
// all through the same condition numbers: reference/quad.h), and the reference's own float and
// double results.
#pragma once

#include "verify/stability/cases.h"

#include <array>
#include <string>
#include <vector>

namespace lightlab::verify::stability {

using Rgba = std::array<double, 4>;
using RgbaL = std::array<long double, 4>;

// What one level should read back at one probe.
struct Expectation {
  RgbaL truth{};                  // exact to ~1e-34, rounded to long double
  std::array<bool, 4> defined{};  // the truth is a finite number
  RgbaL glBound{};                // the specification's allowance (GlSpecification)
  RgbaL floatBound{};      // float's rounding (FloatArithmetic), for the reference's float path
  RgbaL doubleBound{};     // double's (DoubleArithmetic)
  bool unstable = false;   // a discontinuity within the GL allowance
  bool unbounded = false;  // the GL allowance reaches outside the model's range (some channel)
  std::array<bool, 4> channelUnbounded{};  // per channel
  bool floatUnbounded = false;
};

struct ProbeEvaluation {
  // Feedback: the front primary colour of the object-space vertex under the case's modelview.
  Expectation feedback;
  // Probe: the eye-space point (the float eye position GL is given), the probe's face; the
  // colour sum c_pri + c_sec with separate specular.
  Expectation probe;
  glm::vec3 eyePosition{0.0f};               // what the probe level passes to GL
  Rgba referenceFloat{}, referenceDouble{};  // at the probe level
  double condition = 0.0;  // κ: the float bound in units of u = 2^-24 (largest channel)
};

struct CaseEvaluation {
  std::vector<ProbeEvaluation> probes;
  std::string error;  // the reference refused the setup (a bug of the case)
};

CaseEvaluation evaluateCase(const Case& c);

}  // namespace lightlab::verify::stability
