// AVX-512 path: the kernel templates with Lane = xsimd::batch<float, avx512bw> (16 lanes).
#include "instantiate.hpp"

const raypack::detail::IsaKernels& raypack::detail::avx512_kernels() {
  return RAYPACK_ISA::kernel_table<xsimd::batch<float, xsimd::avx512bw>>(Isa::Avx512);
}
