// The raypack Python module (_raypack): Scene, Camera and the ISA queries over
// the public C++ API. raypack/__init__.py re-exports it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <raypack/raypack.hpp>

#include "arrays.hpp"
#include "errors.hpp"
#include "scene_handle.hpp"
#include "streams.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace raypack::python {
namespace {

Isa isa_argument(const std::string& name) {
  Isa isa;
  if (!parse_isa(name, &isa))
    throw py::value_error("isa: expected 'auto', 'scalar', 'avx2' or 'avx512', got '" + name + "'");
  return isa;
}

Method method_argument(const std::string& name) {
  Method method;
  if (!parse_method(name, &method))
    throw py::value_error("method: expected 'stable', 'naive', 'geometric' or 'precise', got '" + name + "'");
  return method;
}

Accel accel_argument(const std::string& name) {
  Accel accel;
  if (!parse_accel(name, &accel))
    throw py::value_error("accel: expected 'auto', 'brute' or 'bvh', got '" + name + "'");
  return accel;
}

Shading shading_argument(const std::string& name) {
  if (name == "lambert") return Shading::Lambert;
  if (name == "facing") return Shading::Facing;
  throw py::value_error("shading: expected 'lambert' or 'facing', got '" + name + "'");
}

unsigned threads_argument(long long threads) {
  if (threads < 0 || threads > 65536)
    throw py::value_error("threads: expected 0 (every core) or a count up to 65536, got " +
                          std::to_string(threads));
  return unsigned(threads);
}

uint32_t pixels_argument(long long value, const char* name) {
  if (value < 1 || value > 4294967295LL)
    throw py::value_error(std::string(name) + ": expected an integer in [1, 4294967295], got " +
                          std::to_string(value));
  return uint32_t(value);
}

StreamOptions stream_options(const std::string& isa, const std::string& method, const std::string& accel,
                             long long threads) {
  return {isa_argument(isa), method_argument(method), accel_argument(accel), threads_argument(threads)};
}

/// A float column of an (N,) or (N, 3) array as N floats.
std::vector<float> column(const py::array& a, py::ssize_t k) {
  std::vector<float> out(std::size_t(a.shape(0)));
  const char* p = static_cast<const char*>(a.data()) + (a.ndim() == 2 ? k * a.strides(1) : 0);
  for (std::size_t i = 0; i < out.size(); ++i, p += a.strides(0)) std::memcpy(&out[i], p, sizeof(float));
  return out;
}

void add_spheres(SceneHandle& scene, const py::handle& centers, const py::handle& radii,
                 const py::handle& albedo) {
  py::array c_array = float32_array(centers, "centers");
  if (c_array.ndim() != 2 || c_array.shape(1) != 3)
    throw py::value_error("centers: expected shape (N, 3), got " + shape_text(c_array));
  const std::size_t n = std::size_t(c_array.shape(0));
  py::array r_array = float32_array(radii, "radii");
  if (r_array.ndim() != 1 || std::size_t(r_array.shape(0)) != n)
    throw py::value_error("radii: expected shape (" + std::to_string(n) + ",), got " + shape_text(r_array));
  // The scene copies the spheres anyway; SoA columns for its call.
  std::vector<float> cols[3] = {column(c_array, 0), column(c_array, 1), column(c_array, 2)};
  std::vector<float> radius = column(r_array, 0);
  std::vector<float> albedo_cols[3];
  if (!albedo.is_none()) {
    py::array a = float32_array(albedo, "albedo");
    const bool grey = a.ndim() == 1 && std::size_t(a.shape(0)) == n;
    const bool rgb = a.ndim() == 2 && std::size_t(a.shape(0)) == n && a.shape(1) == 3;
    if (!grey && !rgb)
      throw py::value_error("albedo: expected None, shape (" + std::to_string(n) + ",) or (" +
                            std::to_string(n) + ", 3), got " + shape_text(a));
    for (int k = 0; k < 3; ++k) albedo_cols[k] = column(a, grey ? 0 : k);
  }
  auto ptr = [](const std::vector<float>& v) { return v.empty() ? nullptr : v.data(); };
  if (n == 0) return scene.change([](Scene& s) { return s.add_spheres(0, nullptr, nullptr, nullptr, nullptr); });
  scene.change([&](Scene& s) {
    return s.add_spheres(n, cols[0].data(), cols[1].data(), cols[2].data(), radius.data(), ptr(albedo_cols[0]),
                         ptr(albedo_cols[1]), ptr(albedo_cols[2]));
  });
}

Camera make_camera(const py::handle& pos, const py::handle& look_at, const py::handle& up, float vfov_deg,
                   long long width, long long height) {
  Camera c;
  read_vec3(pos, "pos", c.pos);
  read_vec3(look_at, "look_at", c.look_at);
  read_vec3(up, "up", c.up);
  c.vfov_deg = vfov_deg;
  c.width = pixels_argument(width, "width");
  c.height = pixels_argument(height, "height");
  return c;
}

py::tuple vec3_tuple(const float v[3]) { return py::make_tuple(v[0], v[1], v[2]); }

py::array render_image(const SceneHandle& scene, const Camera& camera, const std::string& isa,
                 const std::string& method, const std::string& accel, const std::string& shading, bool shadows,
                 long long threads) {
  RenderOptions o;
  o.isa = isa_argument(isa);
  o.method = method_argument(method);
  o.accel = accel_argument(accel);
  o.shading = shading_argument(shading);
  o.shadows = shadows;
  o.threads = threads_argument(threads);
  // The library's own limit, checked before the image is allocated.
  if (uint64_t(camera.width) * camera.height > (uint64_t(1) << 28))
    throw py::value_error("camera: " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                          " exceeds the limit of 2^28 pixels");
  py::array_t<float> image({py::ssize_t(camera.height), py::ssize_t(camera.width), py::ssize_t(3)});
  float* rgb = image.mutable_data();
  throw_status(scene.read([&](const Scene* s) {
    if (s == nullptr) return SceneHandle::released_status();
    return raypack::render(*s, camera, o, rgb);
  }));
  return image;
}

}  // namespace
}  // namespace raypack::python

PYBIND11_MODULE(_raypack, m) {
  using namespace raypack;
  using namespace raypack::python;
  m.doc() = "raypack: a SIMD ray/sphere kernel; numpy rays in, hits and images out.";
  register_errors(m);
  m.attr("__version__") = raypack::version();

  m.def("best_isa", [] { return std::string(isa_name(raypack::best_isa())); },
        "The best instruction-set path the CPU and OS support: 'scalar', 'avx2' or 'avx512'.");
  m.def("isa_supported", [](const std::string& name) { return raypack::isa_supported(isa_argument(name)); },
        "name"_a, "True if the CPU and OS can run the path ('auto' and 'scalar' always).");

  py::class_<Camera>(m, "Camera", "A pinhole camera; row 0 of the image is its top.")
      .def(py::init(&make_camera), "pos"_a, "look_at"_a, "up"_a = py::make_tuple(0, 1, 0),
           "vfov_deg"_a = 60.0f, "width"_a = 640, "height"_a = 480)
      .def_property_readonly("pos", [](const Camera& c) { return vec3_tuple(c.pos); })
      .def_property_readonly("look_at", [](const Camera& c) { return vec3_tuple(c.look_at); })
      .def_property_readonly("up", [](const Camera& c) { return vec3_tuple(c.up); })
      .def_readonly("vfov_deg", &Camera::vfov_deg)
      .def_readonly("width", &Camera::width)
      .def_readonly("height", &Camera::height)
      .def("__repr__", [](const Camera& c) {
        return "Camera(pos=" + std::string(py::repr(vec3_tuple(c.pos))) +
               ", look_at=" + std::string(py::repr(vec3_tuple(c.look_at))) +
               ", up=" + std::string(py::repr(vec3_tuple(c.up))) + ", vfov_deg=" + std::to_string(c.vfov_deg) +
               ", width=" + std::to_string(c.width) + ", height=" + std::to_string(c.height) + ")";
      });

  py::class_<SceneHandle>(m, "Scene", "Spheres and distant lights; read-only once committed.")
      .def(py::init<>())
      .def("add_spheres", &add_spheres, "centers"_a, "radii"_a, "albedo"_a = py::none(),
           "Adds N spheres: centers (N, 3), radii (N,), albedo None (0.18), (N,) grey or (N, 3) RGB.")
      .def(
          "add_distant_light",
          [](SceneHandle& s, const py::handle& direction, const py::handle& color, float intensity) {
            DistantLight l;
            read_vec3(direction, "direction", l.direction);
            read_vec3(color, "color", l.color);
            l.intensity = intensity;
            s.change([&](Scene& scene) { return scene.add_distant_light(l); });
          },
          "direction"_a, "color"_a = py::make_tuple(1, 1, 1), "intensity"_a = 1.0f,
          "Adds a light infinitely far away; direction is the way the light travels.")
      .def(
          "set_background",
          [](SceneHandle& s, const py::handle& rgb) {
            float c[3];
            read_vec3(rgb, "rgb", c);
            s.change([&](Scene& scene) { return scene.set_background(c[0], c[1], c[2]); });
          },
          "rgb"_a, "The colour of rays that hit nothing.")
      .def(
          "commit",
          [](SceneHandle& s, long long threads) {
            const unsigned n = threads_argument(threads);
            s.change([n](Scene& scene) { return scene.commit(n); });
          },
          "threads"_a = 0, "Lays the scene out for tracing (the BVH on `threads` cores, 0: all).")
      .def(
          "intersect",
          [](const SceneHandle& s, const py::handle& o, const py::handle& d, const py::handle& tnear,
             const py::handle& tfar, const std::string& isa, const std::string& method, const std::string& accel,
             long long threads) { return intersect(s, o, d, tnear, tfar, stream_options(isa, method, accel, threads)); },
          "origins"_a, "directions"_a, "tnear"_a = py::none(), "tfar"_a = py::none(), py::kw_only(),
          "isa"_a = "auto", "method"_a = "stable", "accel"_a = "auto", "threads"_a = 0,
          "Nearest hits: a dict of 't' (M,), 'sphere' (M,) and 'normal' (M, 3).")
      .def(
          "occluded",
          [](const SceneHandle& s, const py::handle& o, const py::handle& d, const py::handle& tnear,
             const py::handle& tfar, const std::string& isa, const std::string& method, const std::string& accel,
             long long threads) { return occluded(s, o, d, tnear, tfar, stream_options(isa, method, accel, threads)); },
          "origins"_a, "directions"_a, "tnear"_a = py::none(), "tfar"_a = py::none(), py::kw_only(),
          "isa"_a = "auto", "method"_a = "stable", "accel"_a = "auto", "threads"_a = 0,
          "(M,) bool: True where a sphere lies in [tnear, tfar] of the ray.")
      .def("render", &render_image, "camera"_a, py::kw_only(), "isa"_a = "auto", "method"_a = "stable",
           "accel"_a = "auto", "shading"_a = "lambert", "shadows"_a = true, "threads"_a = 0,
           "A (height, width, 3) float32 linear RGB image.")
      .def("release", &SceneHandle::release, "Frees the scene now; later use raises NotCommittedError.")
      .def("__enter__", [](SceneHandle& s) -> SceneHandle& { return s; }, py::return_value_policy::reference)
      .def("__exit__", [](SceneHandle& s, const py::args&) { s.release(); })
      .def_property_readonly("committed", &SceneHandle::committed)
      .def_property_readonly("released", &SceneHandle::released)
      .def_property_readonly("sphere_count", &SceneHandle::sphere_count)
      .def_property_readonly("light_count", &SceneHandle::light_count)
      .def("__repr__", [](const SceneHandle& s) {
        if (s.released()) return std::string("<raypack.Scene released>");
        return "<raypack.Scene " + std::to_string(s.sphere_count()) + " spheres, " +
               std::to_string(s.light_count()) + " lights" + (s.committed() ? ", committed>" : ">");
      });
}
