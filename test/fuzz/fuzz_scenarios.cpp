// libFuzzer target: harmonic_nav's scenarios parser (see fuzz_targets.hpp). Seeds in
// test/fuzz/corpus/fuzz_scenarios/, kept crash inputs in test/fuzz/regressions/fuzz_scenarios/.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hn_fuzz::scenarios(data, size);
  return 0;
}
