#include "harmonic_nav/core/version.hpp"

namespace harmonic_nav {

const char* version() { return HARMONIC_NAV_VERSION; }

}  // namespace harmonic_nav
