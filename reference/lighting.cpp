// Explicit instantiations: the equation compiles once here for the plain scalars (the bounds
// compile in bound.cpp and quad.cpp).
#include "reference/lighting.h"

namespace lightlab::reference {

template class Lighting<float>;
template class Lighting<double>;
template class Lighting<long double>;

}  // namespace lightlab::reference
