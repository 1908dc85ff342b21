// libFuzzer entry: RAYPACK_FUZZ_ENTRY names the target function (see fuzz_targets.hpp).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return raypack::fuzz::RAYPACK_FUZZ_ENTRY(data, size);
}
