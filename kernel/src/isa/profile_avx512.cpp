// AVX-512 path's cut tile kernels (profile_kernels.hpp), 16 lanes.
#include "instantiate_profile.hpp"

const raypack::detail::ProfileKernels& raypack::detail::avx512_profile_kernels() {
  return RAYPACK_ISA::profile_table<xsimd::batch<float, xsimd::avx512bw>>(avx512_kernels());
}
