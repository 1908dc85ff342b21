// AVX2 path's cut tile kernels (profile_kernels.hpp), 8 lanes.
#include "instantiate_profile.hpp"

const raypack::detail::ProfileKernels& raypack::detail::avx2_profile_kernels() {
  return RAYPACK_ISA::profile_table<xsimd::batch<float, xsimd::fma3<xsimd::avx2>>>(avx2_kernels());
}
