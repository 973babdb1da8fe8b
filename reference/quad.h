// The truth for the GL pipeline: the lighting equation (lighting.h) evaluated in __float128
// (GCC's libquadmath, 113-bit significand), so that long double, double and float all have a
// measurable error. And Bound<Quad, Model> (bound.h), the running error analysis whose value is
// that truth, for an arithmetic `Model` (FloatArithmetic, DoubleArithmetic, or GL's "1 part in
// 10⁵", GlSpecification, §2.1.1), instantiated in quad.cpp.
//
// docs/error-bounds.md derives every rule and the condition numbers they add up to.
#pragma once

#include "reference/bound.h"
#include "reference/lighting.h"
#include "reference/lighting_setup.h"

#include <glm/glm.hpp>

#include <string>

namespace lightlab::reference {

using Quad = __float128;

// + − × ÷ are the compiler's (correctly rounded, round to nearest); these call libquadmath.
template <>
struct ScalarOps<Quad> {
  static Quad sqrt(Quad x);
  // 0⁰ = 1 (§2.1.1, and the exponent-0 case of §2.14.1); powq(x, 0) is 1 for every x as well.
  static Quad pow(Quad x, Quad y);
  static Quad maxZero(Quad x) { return x > Quad(0) ? x : Quad(0); }
  static Quad clampUnit(Quad x) { return x > Quad(0) ? (x < Quad(1) ? x : Quad(1)) : Quad(0); }
  static Quad ifPositive(Quad x, Quad a) { return x > Quad(0) ? a : Quad(0); }
  static Quad ifAtLeast(Quad x, Quad c, Quad a) { return x >= c ? a : Quad(0); }
};

// cos(cutoff) exactly (to 113 bits): cos(c·π/180), 0 at 90° (cos(π/2) = 0, where the rounded
// π/2 would give 1e-34), the cosine itself beyond 90 (180: −1, never used: no spot).
template <>
Quad spotCosCutoff<Quad>(float cutoffDegrees);

// Conversions for reports: the nearest long double (64-bit significand) and a decimal string.
std::string toString(Quad x, int significantDigits = 36);
bool isFinite(Quad x);
Quad quadAbs(Quad x);

// The eye-space normal as GL uses it: as given, or normalized (GL_NORMALIZE: DP3, RSQ, MUL).
template <class T>
glm::vec<3, T> glNormal(const glm::vec<3, T>& n, bool normalize) {
  return normalize ? lighting_detail::normalizeGpu(n) : n;
}

// The eye-space position GL computes from an object-space vertex: the vertex program's MUL/MAD
// chain over the modelview's columns, ((x·c0 + y·c1) + z·c2) + c3 (transform.h).
template <class T>
glm::vec<4, T> eyeFromObjectPosition(const glm::mat4& m, const glm::vec3& v) {
  glm::vec<4, T> r;
  for (int i = 0; i < 4; ++i) {
    T s = T(v.x) * T(m[0][i]);
    s = s + T(v.y) * T(m[1][i]);
    s = s + T(v.z) * T(m[2][i]);
    s = s + T(m[3][i]);
    r[i] = s;
  }
  return r;
}

extern template class Lighting<Quad>;
extern template class Lighting<Bound<Quad, FloatArithmetic>>;
extern template class Lighting<Bound<Quad, DoubleArithmetic>>;
extern template class Lighting<Bound<Quad, GlSpecification>>;

}  // namespace lightlab::reference
