// libFuzzer target: the task-command parser accepts or throws InputError, nothing else.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "harmonic_nav/core/steering/approach.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const harmonic_nav::steering::TaskCommand c = harmonic_nav::steering::parseTaskCommand(text);
    if (!std::isfinite(c.destination.x) || !std::isfinite(c.destination.y) || !(c.speed >= 0.0)) std::abort();
  } catch (const harmonic_nav::InputError&) {
  }
  return 0;
}
