/* A C99 program outside raypack, built against the installed package (CMake,
 * pkg-config) and through add_subdirectory: traces rays of its own against
 * spheres, checks the hits with its own double-precision formula, renders. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <raypack/raypack.h>

#define RAY_COUNT 37 /* not a multiple of any packet width */

static int failures = 0;

static void expect(int ok, const char* what) {
  if (!ok) {
    fprintf(stderr, "consumer: FAILED %s (last error: %s)\n", what, rp_last_error());
    ++failures;
  }
}

/* Nearest t of the ray o + t d with the sphere (c, r), or -1 for a miss. */
static double reference_t(const double o[3], const double d[3], const double c[3], double r) {
  const double f[3] = {o[0] - c[0], o[1] - c[1], o[2] - c[2]};
  const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
  const double cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
  const double disc = b * b - a * cc;
  if (disc < 0.0) return -1.0;
  const double t0 = (-b - sqrt(disc)) / a;
  return t0 >= 0.0 ? t0 : -1.0;
}

int main(void) {
  const float cx[2] = {0.f, 3.f}, cy[2] = {0.f, 0.5f}, cz[2] = {-5.f, -8.f}, radius[2] = {1.f, 2.f};
  float ox[RAY_COUNT], oy[RAY_COUNT], oz[RAY_COUNT], dx[RAY_COUNT], dy[RAY_COUNT], dz[RAY_COUNT];
  float tnear[RAY_COUNT], tfar[RAY_COUNT], t[RAY_COUNT], nx[RAY_COUNT], ny[RAY_COUNT], nz[RAY_COUNT];
  int32_t sphere[RAY_COUNT];
  uint8_t blocked[RAY_COUNT];
  RPrays rays;
  RPhits hits;
  RPcamera camera = {{0.f, 0.f, 0.f}, {0.f, 0.f, -1.f}, {0.f, 1.f, 0.f}, 60.f, 32, 24};
  float* rgb;
  RPscene scene;
  int i, k;

  printf("raypack %s, best ISA %d\n", rp_version(), (int)rp_best_isa());
  scene = rp_scene_new();
  expect(scene != NULL, "rp_scene_new");
  expect(rp_intersect(scene, RP_ISA_AUTO, RP_METHOD_STABLE, 0, &rays, &hits) == RP_ERROR_NOT_COMMITTED,
         "rp_intersect before commit is refused");
  expect(rp_scene_add_spheres(scene, 2, cx, cy, cz, radius, NULL, NULL, NULL) == RP_OK, "add_spheres");
  expect(rp_scene_add_distant_light(scene, -1.f, -1.f, -1.f, 1.f, 1.f, 1.f, 3.f) == RP_OK, "add_distant_light");
  expect(rp_scene_set_background(scene, 0.1f, 0.2f, 0.3f) == RP_OK, "set_background");
  expect(rp_scene_commit(scene) == RP_OK, "commit");
  expect(rp_scene_add_spheres(scene, 2, cx, cy, cz, radius, NULL, NULL, NULL) == RP_ERROR_COMMITTED,
         "add after commit is refused");

  for (i = 0; i < RAY_COUNT; ++i) {
    ox[i] = 0.f, oy[i] = 0.f, oz[i] = 0.f;
    dx[i] = -0.3f + 0.02f * (float)i, dy[i] = 0.01f * (float)(i % 5), dz[i] = -1.f - 0.1f * (float)(i % 3);
    tnear[i] = 0.f, tfar[i] = INFINITY;
  }
  rays.org_x = ox, rays.org_y = oy, rays.org_z = oz;
  rays.dir_x = dx, rays.dir_y = dy, rays.dir_z = dz;
  rays.tnear = tnear, rays.tfar = tfar;
  hits.t = t, hits.sphere = sphere, hits.ng_x = nx, hits.ng_y = ny, hits.ng_z = nz;
  expect(rp_intersect(scene, RP_ISA_AUTO, RP_METHOD_STABLE, RAY_COUNT, &rays, &hits) == RP_OK, "rp_intersect");
  expect(rp_occluded(scene, RP_ISA_AUTO, RP_METHOD_STABLE, RAY_COUNT, &rays, blocked) == RP_OK, "rp_occluded");
  for (i = 0; i < RAY_COUNT; ++i) {
    const double o[3] = {ox[i], oy[i], oz[i]}, d[3] = {dx[i], dy[i], dz[i]};
    double best = -1.0;
    int best_sphere = -1;
    for (k = 0; k < 2; ++k) {
      const double c[3] = {cx[k], cy[k], cz[k]};
      const double tk = reference_t(o, d, c, radius[k]);
      if (tk >= 0.0 && (best < 0.0 || tk < best)) best = tk, best_sphere = k;
    }
    expect(sphere[i] == best_sphere, "nearest sphere matches the reference");
    expect(blocked[i] == (best_sphere >= 0), "occlusion matches the reference");
    if (best_sphere >= 0 && sphere[i] == best_sphere) {
      const double len = sqrt(nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]);
      expect(fabs(t[i] - best) <= 1e-4 * best, "hit distance matches the reference");
      expect(fabs(len - 1.0) < 1e-4, "normal has unit length");
    } else if (best_sphere < 0) {
      expect(isinf(t[i]) && t[i] > 0.f, "a miss gives t = +inf");
    }
  }

  rgb = malloc(sizeof(float) * 3 * camera.width * camera.height);
  expect(rgb != NULL, "malloc");
  expect(rp_render(scene, &camera, RP_ISA_AUTO, RP_METHOD_STABLE, 1, 0, rgb) == RP_OK, "rp_render");
  /* The corner sees the background; the centre sees the lit sphere. */
  expect(rgb[0] == 0.1f && rgb[1] == 0.2f && rgb[2] == 0.3f, "corner pixel is the background");
  {
    const float* centre = rgb + 3 * ((camera.height / 2) * camera.width + camera.width / 2);
    expect(centre[0] > 0.f && !(centre[0] == 0.1f && centre[1] == 0.2f), "centre pixel is lit");
  }
  camera.vfov_deg = NAN;
  expect(rp_render(scene, &camera, RP_ISA_AUTO, RP_METHOD_STABLE, 1, 0, rgb) == RP_ERROR_INVALID_ARGUMENT,
         "a NaN field of view is refused");
  printf("last error: %s\n", rp_last_error());
  free(rgb);
  rp_scene_release(scene);
  rp_scene_release(NULL);
  if (failures != 0) return 1;
  printf("consumer: ok\n");
  return 0;
}
