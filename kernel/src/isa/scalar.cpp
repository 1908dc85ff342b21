// Scalar path: the kernel templates with Lane = float (one ray per packet).
// Compiled for the baseline x86-64 ISA; runs on any CPU.
#include "instantiate.hpp"

const raypack::detail::IsaKernels& raypack::detail::scalar_kernels() {
  return RAYPACK_ISA::kernel_table<float>(Isa::Scalar);
}
