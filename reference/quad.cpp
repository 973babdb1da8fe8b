// __float128 through libquadmath, and the explicit instantiations of the equation on it.
#include "reference/quad.h"

#include <quadmath.h>

namespace lightlab::reference {

Quad ScalarOps<Quad>::sqrt(Quad x) { return sqrtq(x); }

Quad ScalarOps<Quad>::pow(Quad x, Quad y) { return y == Quad(0) ? Quad(1) : powq(x, y); }

namespace {
Quad pi() { return Quad(4) * atanq(Quad(1)); }  // no Q literals: the build is -std=c++20
}  // namespace

template <>
Quad spotCosCutoff<Quad>(float cutoffDegrees) {
  return exactSpotCosCutoff(cutoffDegrees, pi(), [](Quad x) { return cosq(x); });
}

std::string toString(Quad x, int significantDigits) {
  char buffer[128];
  quadmath_snprintf(buffer, sizeof buffer, "%.*Qg", significantDigits, x);
  return buffer;
}

bool isFinite(Quad x) { return finiteq(x) != 0; }

Quad quadAbs(Quad x) { return fabsq(x); }

template class Lighting<Quad>;
template class Lighting<Bound<Quad, FloatArithmetic>>;
template class Lighting<Bound<Quad, DoubleArithmetic>>;
template class Lighting<Bound<Quad, GlSpecification>>;

}  // namespace lightlab::reference
