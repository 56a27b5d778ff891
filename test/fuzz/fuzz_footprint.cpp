// libFuzzer target: ROS footprint strings and the collision queries on what parses
// (hn_fuzz::footprint). Seeds in test/fuzz/corpus/fuzz_footprint/; replayed by
// test/core/test_fuzz_regressions.cpp.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hn_fuzz::footprint(data, size);
  return 0;
}
