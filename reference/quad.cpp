// __float128 through libquadmath, and the explicit instantiations of the equation on it.
#include "reference/quad.h"

#include <quadmath.h>

#include <cmath>

namespace lightlab::reference {

Quad ScalarOps<Quad>::sqrt(Quad x) { return sqrtq(x); }

Quad ScalarOps<Quad>::pow(Quad x, Quad y) { return y == Quad(0) ? Quad(1) : powq(x, y); }

namespace {
Quad pi() { return Quad(4) * atanq(Quad(1)); }  // no Q literals: the build is -std=c++20
}  // namespace

template <>
Quad spotCosCutoff<Quad>(float cutoffDegrees) {
  if (cutoffDegrees == 90.0f) return Quad(0);  // cos(90°) = 0 exactly (§2.14.1 spot test)
  Quad c = cosq(Quad(cutoffDegrees) * pi() / Quad(180));
  if (cutoffDegrees <= 90.0f && c < Quad(0)) c = Quad(0);
  return c;
}

std::string toString(Quad x, int significantDigits) {
  char buffer[128];
  quadmath_snprintf(buffer, sizeof buffer, "%.*Qg", significantDigits, x);
  return buffer;
}

bool isFinite(Quad x) { return finiteq(x) != 0; }

Quad quadAbs(Quad x) { return fabsq(x); }

namespace quad_detail {

long double glCosCutoffError(float cutoffDegrees) {
  // One operation on the angle (c·π/180, relative 10⁻⁵: the cosine moves by |sin c|·c_rad·10⁻⁵)
  // and one on the cosine (10⁻⁵·|cos c|), §2.1.1.
  constexpr long double kPi = 3.141592653589793238462643383279502884L;
  const long double c = static_cast<long double>(cutoffDegrees) * kPi / 180.0L;
  return GlSpecification::unit * (c * std::fabs(std::sin(c)) + std::fabs(std::cos(c)));
}

}  // namespace quad_detail

template class Lighting<Quad>;
template class Lighting<QuadBound<FloatArithmetic>>;
template class Lighting<QuadBound<DoubleArithmetic>>;
template class Lighting<QuadBound<GlSpecification>>;

}  // namespace lightlab::reference
