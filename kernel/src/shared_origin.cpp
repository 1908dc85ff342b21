// Building a scene's shared-origin constants (shared_origin.hpp) for one
// origin: baseline code, run once per render or stream call before the ISA
// kernels read the rows.
#include "shared_origin.hpp"

#include "scene.hpp"

namespace raypack::detail {

void fill_shared_origin(const SceneView& s, const float origin[3], Method method, SharedOriginStorage& storage,
                        SharedOriginSpheres* out) {
  const std::size_t n = s.sphere_count;
  // Rows padded as the scene's are (zeros past the last sphere), so a kernel
  // may read a full lane set from any sphere index.
  const std::size_t stride = s.padded_count;
  storage.floats.assign(stride * SharedOriginSpheres::kFloatsPerSphere, 0.f);
  if (method == Method::Precise) storage.doubles.resize(n * SharedOriginSpheres::kDoublesPerSphere);
  float* const base = storage.floats.data();
  float *fx = base, *fy = base + stride, *fz = base + 2 * stride, *f2 = base + 3 * stride, *k = base + 4 * stride;
  double* precise = method == Method::Precise ? storage.doubles.data() : nullptr;
  for (std::size_t i = 0; i < n; ++i)
    shared_origin_sphere(origin, s.cx[i], s.cy[i], s.cz[i], s.radius[i], s.radius2[i], &fx[i], &fy[i], &fz[i],
                         &f2[i], &k[i], precise ? precise + i * SharedOriginSpheres::kDoublesPerSphere : nullptr);
  *out = {fx, fy, fz, f2, k, precise};
}

}  // namespace raypack::detail
