// Explicit instantiations: the equation compiles once here for the scalars lightlab uses.
#include "reference/lighting.h"

namespace lightlab::reference {

template class Lighting<float>;
template class Lighting<double>;
template class Lighting<long double>;
template class Lighting<Bounded<FloatRounding>>;

}  // namespace lightlab::reference
