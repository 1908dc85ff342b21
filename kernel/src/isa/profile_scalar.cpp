// Scalar path's cut tile kernels (profile_kernels.hpp), Lane = float.
#include "instantiate_profile.hpp"

const raypack::detail::ProfileKernels& raypack::detail::scalar_profile_kernels() {
  return RAYPACK_ISA::profile_table<float>(scalar_kernels());
}
