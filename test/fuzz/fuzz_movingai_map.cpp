// libFuzzer target: harmonic_nav's movingai map parser (see fuzz_targets.hpp). Seeds in
// test/fuzz/corpus/fuzz_movingai_map/, kept crash inputs in
// test/fuzz/regressions/fuzz_movingai_map/.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hn_fuzz::movingAiMap(data, size);
  return 0;
}
