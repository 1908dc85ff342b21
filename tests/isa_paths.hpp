// The ISA paths the tests run: the parameter list, its names, and the skip
// for a path the CPU or OS lacks; and the methods each path is run with.
// Shared by every test binary.
#pragma once

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "raypack/raypack.hpp"

namespace raypack {
/// gtest prints an ISA parameter by name ("avx2"), not as raw bytes.
inline void PrintTo(Isa isa, std::ostream* os) { *os << isa_name(isa); }
}  // namespace raypack

namespace raypack::testing {

/// The concrete paths, in the order the tests compare them (scalar first).
inline const Isa kAllIsas[] = {Isa::Scalar, Isa::Avx2, Isa::Avx512};

/// Every intersection method.
inline const Method kMethods[] = {Method::Stable, Method::Naive, Method::Geometric, Method::Precise};

/// Test-name suffix for an ISA parameter ("scalar", "avx2", "avx512").
struct IsaName {
  std::string operator()(const ::testing::TestParamInfo<Isa>& info) const { return isa_name(info.param); }
};

}  // namespace raypack::testing

/// Skips (not passes) the current test where the CPU or OS lacks the path.
#define RAYPACK_SKIP_IF_UNSUPPORTED(isa)                                                   \
  do {                                                                                     \
    if (!::raypack::isa_supported(isa))                                                    \
      GTEST_SKIP() << ::raypack::isa_name(isa) << " is not supported by this CPU/OS";      \
  } while (0)
