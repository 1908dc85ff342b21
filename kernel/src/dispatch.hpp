// The ISA choice: CPU and OS feature detection and the kernel table per path.
// Nothing above this names an instruction set.
#pragma once

#include "isa/kernels.hpp"

namespace raypack::detail {

struct CpuFeatures {
  bool avx2 = false;    ///< AVX2 + FMA, with YMM state enabled by the OS
  bool avx512 = false;  ///< F, CD, DQ, BW, VL, with ZMM state enabled by the OS
};

const CpuFeatures& cpu_features();
/// The kernel table of a concrete path (Auto is not accepted here).
const IsaKernels& kernels(Isa isa);

}  // namespace raypack::detail
