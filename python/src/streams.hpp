// Scene.intersect and Scene.occluded: numpy rays through the C++ stream API.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <raypack/raypack.hpp>

#include "scene_handle.hpp"

namespace raypack::python {

namespace py = pybind11;

/// What every stream call takes besides the rays.
struct StreamOptions {
  Isa isa = Isa::Auto;
  Method method = Method::Stable;
  Accel accel = Accel::Auto;
  unsigned threads = 0;  ///< 0: every core
};

/// {"t": (M,) float32, inf on a miss; "sphere": (M,) int32, -1 on a miss;
///  "normal": (M, 3) float32 unit geometric normal, NaN on a miss}.
py::dict intersect(const SceneHandle& scene, const py::handle& origins, const py::handle& directions,
                   const py::handle& tnear, const py::handle& tfar, const StreamOptions& options);

/// (M,) bool: true where a sphere lies in [tnear, tfar] of the ray.
py::array occluded(const SceneHandle& scene, const py::handle& origins, const py::handle& directions,
                   const py::handle& tnear, const py::handle& tfar, const StreamOptions& options);

}  // namespace raypack::python
