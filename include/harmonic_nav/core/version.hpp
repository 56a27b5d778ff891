#pragma once

namespace harmonic_nav {

/// The library's version, "MAJOR.MINOR.PATCH".
const char* version();

}  // namespace harmonic_nav
