// The models' own constants (bound.h), and the equation on the reference's per-pixel bound.
#include "reference/bound.h"

#include <cmath>

namespace lightlab::reference {

long double GlSpecification::cosCutoffError(float cutoffDegrees) {
  // One operation on the angle (c·π/180, relative 10⁻⁵: the cosine moves by |sin c|·c_rad·10⁻⁵)
  // and one on the cosine (10⁻⁵·|cos c|), §2.1.1.
  constexpr long double kPi = 3.141592653589793238462643383279502884L;
  const long double c = static_cast<long double>(cutoffDegrees) * kPi / 180.0L;
  return unit * (c * std::fabs(std::sin(c)) + std::fabs(std::cos(c)));
}

template class Lighting<Bound<long double, FloatRounding>>;

}  // namespace lightlab::reference
