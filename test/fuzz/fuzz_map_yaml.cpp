// libFuzzer target: harmonic_nav's map yaml parser (see fuzz_targets.hpp). Seeds in
// test/fuzz/corpus/fuzz_map_yaml/, kept crash inputs in test/fuzz/regressions/fuzz_map_yaml/.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hn_fuzz::mapYaml(data, size);
  return 0;
}
