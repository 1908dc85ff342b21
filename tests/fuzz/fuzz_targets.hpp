// The fuzz targets' entry points, shared by the libFuzzer binaries (clang,
// tools/fuzz.sh) and the replay of their corpus and findings under ctest (g++).
#pragma once

#include <cstddef>
#include <cstdint>

namespace raypack::fuzz {

/// Feeds bytes to the JSON scene loader; a scene it accepts is built and
/// rendered small. Aborts (a finding) when an invariant breaks.
int scene_file_one_input(const uint8_t* data, std::size_t size);

/// Reads bytes as a script of C API calls: random scenes, random ray streams,
/// random argument mistakes. Aborts when an invariant breaks.
int c_api_one_input(const uint8_t* data, std::size_t size);

}  // namespace raypack::fuzz
