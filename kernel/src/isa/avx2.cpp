// AVX2 path: the kernel templates with Lane = xsimd::batch<float, fma3<avx2>> (8 lanes).
#include "instantiate.hpp"

const raypack::detail::IsaKernels& raypack::detail::avx2_kernels() {
  return RAYPACK_ISA::kernel_table<xsimd::batch<float, xsimd::fma3<xsimd::avx2>>>(Isa::Avx2);
}
