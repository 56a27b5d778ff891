// libFuzzer target: the task-command parser (hn_fuzz::taskCommand).
// Seeds in test/fuzz/corpus/fuzz_task_command/; replayed by test/core/test_fuzz_regressions.cpp.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hn_fuzz::taskCommand(data, size);
  return 0;
}
