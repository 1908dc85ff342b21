// A C++17 program outside raypack, built against the installed package: the
// C++ API and the C API side by side on the same rays, checked against a
// double-precision formula of its own.
#include <cmath>
#include <cstdio>
#include <vector>

#include <raypack/raypack.h>
#include <raypack/raypack.hpp>

namespace {

int failures = 0;

void expect(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "consumer: FAILED %s\n", what);
    ++failures;
  }
}

}  // namespace

int main() {
  std::printf("raypack %s (C API %s), best ISA %s\n", raypack::version(), rp_version(),
              raypack::isa_name(raypack::best_isa()));
  raypack::Scene scene;
  raypack::Sphere ball;
  ball.center[2] = -4.f;
  ball.radius = 1.5f;
  expect(scene.add_sphere(ball).ok(), "C++ add_sphere");
  expect(scene.commit().ok(), "C++ commit");

  RPscene c_scene = rp_scene_new();
  const float cx = 0.f, cy = 0.f, cz = -4.f, r = 1.5f;
  expect(rp_scene_add_spheres(c_scene, 1, &cx, &cy, &cz, &r, nullptr, nullptr, nullptr) == RP_OK, "C add");
  expect(rp_scene_commit(c_scene) == RP_OK, "C commit");

  const std::size_t n = 21;
  std::vector<float> ox(n, 0.f), oy(n, 0.f), oz(n, 0.f), dx(n), dy(n, 0.f), dz(n, -1.f), tnear(n, 0.f),
      tfar(n, INFINITY), t_cpp(n), t_c(n);
  std::vector<int32_t> id_cpp(n), id_c(n);
  for (std::size_t i = 0; i < n; ++i) dx[i] = -0.5f + 0.05f * float(i);
  const raypack::RayStream rays{ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(),
                                tfar.data()};
  expect(raypack::intersect(scene, raypack::Isa::Auto, raypack::Method::Stable, n, rays,
                            raypack::HitStream{t_cpp.data(), id_cpp.data()})
             .ok(),
         "C++ intersect");
  const RPrays c_rays = {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(),
                         tfar.data()};
  RPhits c_hits = {t_c.data(), id_c.data(), nullptr, nullptr, nullptr};
  expect(rp_intersect(c_scene, RP_ISA_AUTO, RP_METHOD_STABLE, n, &c_rays, &c_hits) == RP_OK, "C intersect");
  for (std::size_t i = 0; i < n; ++i) {
    // |f|^2 - (f.d)^2/|d|^2 against r^2, f = origin - centre.
    const double d[3] = {dx[i], dy[i], dz[i]}, f[3] = {0.0, 0.0, 4.0};
    const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
    const double disc = b * b - a * (f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - 1.5 * 1.5);
    const bool hit = disc >= 0.0;
    expect(id_cpp[i] == (hit ? 0 : -1), "C++ hit matches the reference");
    if (hit) expect(std::fabs(t_cpp[i] - (-b - std::sqrt(disc)) / a) < 1e-4, "C++ t matches the reference");
    expect(id_c[i] == id_cpp[i] && (t_c[i] == t_cpp[i] || (std::isinf(t_c[i]) && std::isinf(t_cpp[i]))),
           "C and C++ agree");
  }
  rp_scene_release(c_scene);
  if (failures != 0) return 1;
  std::printf("consumer: ok\n");
  return 0;
}
