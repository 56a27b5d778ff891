// libFuzzer target: harmonic_nav's image parser (see fuzz_targets.hpp). Seeds in
// test/fuzz/corpus/fuzz_image/, kept crash inputs in test/fuzz/regressions/fuzz_image/.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hn_fuzz::image(data, size);
  return 0;
}
