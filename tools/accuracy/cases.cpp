// The accuracy stress suite: each case places spheres, a light and primary
// rays where some float formula is known to break (see shared FACTS).
#include "cases.hpp"

#include <cmath>
#include <cstdio>

#include "scenes/scene_desc.hpp"

namespace raypack::accuracy {
namespace {

struct V3 {
  double x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 unit(V3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }
V3 of(const float* p) { return {p[0], p[1], p[2]}; }
void put(V3 v, float* p) { p[0] = float(v.x), p[1] = float(v.y), p[2] = float(v.z); }

// The length the kernel computes for a stream direction: float products and
// sums in this order (the kernel units use -ffp-contract=off, and so does this one).
float float_length(const float* d) { return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]); }

// Rounds a direction to floats whose float length is exactly 1, nudging the
// largest component by ulps; then the kernel's normalisation is exact.
void float_unit(V3 v, float* d) {
  put(unit(v), d);
  for (int attempt = 0; attempt < 64 && float_length(d) != 1.f; ++attempt) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::fabs(d[i]) > std::fabs(d[k])) k = i;
    // One ulp shorter or longer in magnitude, towards length 1.
    d[k] = std::nextafter(d[k], float_length(d) > 1.f ? 0.f : 2.f * d[k]);
  }
}

// The directions style of the suite being built, and the generator of the
// scaled style's lengths (apart from the geometry's, so every style gets the
// same origins, spheres and aim points).
struct DirectionStyle {
  Directions mode = Directions::Unit;
  tools::SplitMix64 lengths{0};
};
DirectionStyle g_style;

struct Rng {
  tools::SplitMix64 mix;
  double uniform() { return double(mix.next() >> 11) * 0x1p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  V3 direction() {
    const double z = uniform(-1, 1), phi = uniform(0, 2 * M_PI), s = std::sqrt(1 - z * z);
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
};

// Two unit vectors perpendicular to `axis`.
void basis(V3 axis, V3* e1, V3* e2) {
  const V3 a = unit(axis);
  const V3 helper = std::fabs(a.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
  *e1 = unit(cross(a, helper));
  *e2 = cross(a, *e1);
}

AccuracyCase make_case(const std::string& name, const std::string& group, V3 light_travel) {
  AccuracyCase c;
  c.name = name;
  c.group = group;
  // Nudge the light until the unit vector commit() stores has float length 1.
  float dir[3];
  put(light_travel, dir);
  float stored[3];
  for (int attempt = 0; attempt < 64; ++attempt) {
    light_vector(dir, stored);
    if (float_length(stored) == 1.f) break;
    const int k = attempt % 3;  // grow one component by an ulp, in turn
    if (dir[k] != 0.f) dir[k] = std::nextafter(dir[k], 2.f * dir[k]);
  }
  for (int i = 0; i < 3; ++i) c.light_direction[i] = dir[i];
  return c;
}

// The direction towards `v` in the suite's style.
void style_direction(V3 v, float* d) {
  switch (g_style.mode) {
    case Directions::Unit:
      float_unit(v, d);
      break;
    case Directions::Given:
      put(unit(v), d);
      break;
    case Directions::Scaled: {
      const double u = double(g_style.lengths.next() >> 11) * 0x1p-53;
      put(unit(v) * std::pow(10.0, -3.0 + 6.0 * u), d);
      break;
    }
  }
}

RefRay ray_to(const float* org, V3 target) {
  RefRay r;
  for (int i = 0; i < 3; ++i) r.org[i] = org[i];
  style_direction(target - of(org), r.dir);
  r.tnear = 0.f;
  r.tfar = HUGE_VALF;
  return r;
}

RefRay ray_along(const float* org, V3 direction) { return ray_to(org, of(org) + direction); }

RefSphere sphere(V3 center, double radius) {
  RefSphere s;
  put(center, s.center);
  s.radius = float(radius);
  return s;
}

std::string ratio_name(const char* prefix, double k) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%.3g", prefix, k);
  return buf;
}

// A unit sphere k radii from a camera near the origin; rays aimed over a disc of
// 1.5 radii (`tangent` instead aims at 1 ± 10^-U(1, 8) radii: both sides of the silhouette).
AccuracyCase far_sphere(double k, bool tangent, std::size_t n, Rng& rng) {
  const float org[3] = {0.3f, -0.2f, 0.45f};
  const V3 axis = unit({0.48, 0.36, -0.8});
  AccuracyCase c = make_case(ratio_name(tangent ? "tangent" : "far", k), tangent ? "tangent" : "far",
                             axis * 1.0 + V3{0.3, -0.5, 0.1});
  c.distance_ratio = k;
  c.spheres.push_back(sphere(of(org) + axis * k, 1.0));
  const V3 center = of(c.spheres[0].center);
  V3 e1, e2;
  basis(center - of(org), &e1, &e2);
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = rng.uniform(0, 2 * M_PI);
    double s;
    if (tangent) {
      s = 1.0 + (rng.uniform() < 0.5 ? -1 : 1) * std::pow(10.0, -rng.uniform(1, 8));
    } else {
      s = 1.5 * std::sqrt(rng.uniform());
    }
    c.rays.push_back(ray_to(org, center + (e1 * std::cos(phi) + e2 * std::sin(phi)) * s));
  }
  return c;
}

// Camera `height` above a sphere of `radius` (centre straight below): rays
// down, at random, and grazing the horizon on both sides.
AccuracyCase near_surface(const std::string& name, const std::string& group, V3 center, double radius,
                          double min_height, double max_height, std::size_t n, Rng& rng) {
  AccuracyCase c = make_case(name, group, {0.3, -1.0, 0.2});
  c.near_surface = true;
  c.spheres.push_back(sphere(center, radius));
  const V3 ctr = of(c.spheres[0].center);
  for (std::size_t i = 0; i < n; ++i) {
    const double h = min_height * std::pow(max_height / min_height, rng.uniform());
    float org[3];
    put(ctr + V3{rng.uniform(-8, 8), radius + h, rng.uniform(-8, 8)}, org);
    const double actual_h = std::sqrt(dot(of(org) - ctr, of(org) - ctr)) - radius;
    // Depression angle of the horizon (none from inside: a small angle stands in).
    const double horizon = actual_h > 0 ? std::acos(radius / (radius + actual_h)) : 1e-3;
    const double pick = rng.uniform();
    double elevation;
    if (pick < 0.4) {
      elevation = -std::pow(10.0, rng.uniform(-3, std::log10(M_PI / 2)));
    } else if (pick < 0.8) {
      elevation = -horizon * (1 + (rng.uniform() < 0.5 ? -1 : 1) * std::pow(10.0, -rng.uniform(1, 6)));
    } else {
      elevation = rng.uniform(-M_PI / 2, 0.1);
    }
    const double az = rng.uniform(0, 2 * M_PI);
    const V3 up = unit(of(org) - ctr);
    V3 e1, e2;
    basis(up, &e1, &e2);
    const V3 horizontal = e1 * std::cos(az) + e2 * std::sin(az);
    c.rays.push_back(ray_along(org, horizontal * std::cos(elevation) + up * std::sin(elevation)));
  }
  return c;
}

// A sphere near the camera, both a million units from the world origin.
AccuracyCase far_from_origin(const std::string& name, double radius, V3 camera_offset, std::size_t n, Rng& rng) {
  AccuracyCase c = make_case(name, "far_origin", {-0.4, -0.8, -0.6});
  c.spheres.push_back(sphere({1.0e6, 2.5e5, -4.0e5}, radius));
  const V3 center = of(c.spheres[0].center);
  float org[3];
  put(center + camera_offset, org);
  c.distance_ratio = std::sqrt(dot(of(org) - center, of(org) - center)) / radius;
  V3 e1, e2;
  basis(center - of(org), &e1, &e2);
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = rng.uniform(0, 2 * M_PI), s = 1.5 * radius * std::sqrt(rng.uniform());
    c.rays.push_back(ray_to(org, center + (e1 * std::cos(phi) + e2 * std::sin(phi)) * s));
  }
  return c;
}

// Origins anywhere inside a large sphere, random directions.
AccuracyCase inside(double radius, std::size_t n, Rng& rng) {
  AccuracyCase c = make_case(ratio_name("inside_r", radius), "inside", {0.2, 0.9, -0.3});
  c.spheres.push_back(sphere({0.1 * radius, -0.3 * radius, 0.2 * radius}, radius));
  const V3 center = of(c.spheres[0].center);
  for (std::size_t i = 0; i < n; ++i) {
    float org[3];
    put(center + rng.direction() * (0.99 * radius * std::cbrt(rng.uniform())), org);
    c.rays.push_back(ray_along(org, rng.direction()));
  }
  return c;
}

// Two concentric spheres R and R(1 + gap); origins in the gap, random directions:
// the inner sphere's near hit must not be lost to the outer one.
AccuracyCase shell(double radius, double gap, std::size_t n, Rng& rng) {
  char name[64];
  std::snprintf(name, sizeof name, "shell_r%g_gap%.0e", radius, gap);
  AccuracyCase c = make_case(name, "shell", {-0.5, -0.7, 0.4});
  c.near_surface = true;
  const V3 center = {0.3 * radius, -0.2 * radius, -4.0 * radius};
  c.spheres.push_back(sphere(center, radius));
  c.spheres.push_back(sphere(center, radius * (1 + gap)));
  const V3 ctr = of(c.spheres[0].center);
  for (std::size_t i = 0; i < n; ++i) {
    float org[3];
    put(ctr + rng.direction() * (radius * (1 + gap * rng.uniform(0.1, 0.9))), org);
    c.rays.push_back(ray_along(org, rng.direction()));
  }
  return c;
}

// Two unit spheres side by side, `gap` apart (0: touching); the light shines
// from the first towards the second, so the contact region is in shadow.
AccuracyCase pair(double gap, std::size_t n, Rng& rng) {
  char name[64];
  if (gap == 0) {
    std::snprintf(name, sizeof name, "touching");
  } else {
    std::snprintf(name, sizeof name, "pair_gap%.0e", gap);
  }
  AccuracyCase c = make_case(name, "touching", {-1.0, -0.15, 0.2});
  c.spheres.push_back(sphere({-1.0, 0.0, -6.0}, 1.0));
  c.spheres.push_back(sphere({1.0 + gap, 0.0, -6.0}, 1.0));
  const float org[3] = {0.05f, 0.6f, 0.0f};
  c.distance_ratio = 6.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double spread = rng.uniform() < 0.5 ? 0.05 : 0.6;
    c.rays.push_back(ray_to(org, {rng.uniform(-spread, spread), rng.uniform(-spread, spread), -6.0}));
  }
  return c;
}

// Rays aimed at the terminator of a lone sphere, where N·L = 10^-U(1, 7):
// occlusion rays there leave almost tangent, the hardest test of the offset.
AccuracyCase terminator(const std::string& name, V3 center, double radius, std::size_t n, Rng& rng) {
  const V3 travel = {-0.3, -0.8, 0.5};
  AccuracyCase c = make_case(name, "terminator", travel);
  c.spheres.push_back(sphere(center, radius));
  const V3 ctr = of(c.spheres[0].center);
  float stored[3];
  light_vector(c.light_direction, stored);
  const V3 to_light = of(stored);
  V3 e1, e2;
  basis(to_light, &e1, &e2);
  float org[3];
  put(ctr + e1 * (4 * radius) + to_light * (0.5 * radius), org);
  c.distance_ratio = std::sqrt(dot(of(org) - ctr, of(org) - ctr)) / radius;
  for (std::size_t i = 0; i < n; ++i) {
    // A point of the terminator band on the camera's side of the sphere.
    const double phi = rng.uniform(-1.0, 1.0);
    const double cos_light = std::pow(10.0, -rng.uniform(1, 7));
    const V3 around = e1 * std::cos(phi) + e2 * std::sin(phi);
    const V3 normal = around * std::sqrt(1 - cos_light * cos_light) + to_light * cos_light;
    c.rays.push_back(ray_to(org, ctr + normal * radius));
  }
  return c;
}

}  // namespace

void light_vector(const float direction[3], float out[3]) {
  // As raypack's Scene::commit: L = -direction / |direction| in double, rounded once.
  const double x = direction[0], y = direction[1], z = direction[2];
  const double len = std::sqrt(x * x + y * y + z * z);
  out[0] = float(-x / len), out[1] = float(-y / len), out[2] = float(-z / len);
}

const char* directions_name(Directions d) {
  switch (d) {
    case Directions::Unit: return "unit";
    case Directions::Given: return "given";
    case Directions::Scaled: return "scaled";
  }
  return "?";
}

namespace {

std::vector<AccuracyCase> build_style(std::size_t n, uint64_t seed) {
  Rng rng{{seed}};
  std::vector<AccuracyCase> suite;
  for (int i = 0; i <= 12; ++i) {
    const double k = std::pow(10.0, 1.0 + 0.5 * i);
    suite.push_back(far_sphere(k, false, n, rng));
    if (i == 5) suite.push_back(far_sphere(4096, false, n, rng));
  }
  for (double k : {2.0, 64.0, 4096.0, 1e5}) suite.push_back(far_sphere(k, true, n, rng));
  suite.push_back(near_surface("ground_r1e5", "ground", {0, -1e5, 0}, 1e5, 1, 1, n, rng));
  suite.push_back(near_surface("planet", "planet", {0, 0, 0}, 6.371e6, 1, 1000, n, rng));
  suite.push_back(far_from_origin("far_origin_r1", 1.0, {3, 1.5, 5}, n, rng));
  suite.push_back(far_from_origin("far_origin_r100", 100.0, {180, 90, 216}, n, rng));
  suite.push_back(inside(1e4, n, rng));
  suite.push_back(near_surface("inside_r1e5_near_surface", "inside", {0, 0, 0}, 1e5, -1, -1, n, rng));
  for (double gap : {1e-2, 1e-3, 1e-4, 1e-5}) suite.push_back(shell(1.0, gap, n, rng));
  suite.push_back(shell(1000.0, 1e-4, n, rng));
  for (double gap : {0.0, 1e-3, 1e-5}) suite.push_back(pair(gap, n, rng));
  suite.push_back(terminator("terminator_r1", {0.5, -0.3, -5}, 1.0, n, rng));
  suite.push_back(terminator("terminator_r1e-3", {0.5e-3, -0.3e-3, -5e-3}, 1e-3, n, rng));
  suite.push_back(terminator("terminator_r1e3", {500, -300, -5000}, 1e3, n, rng));
  suite.push_back(terminator("terminator_far_origin", {1.0e6, 2.5e5, -4.0e5}, 1.0, n, rng));
  return suite;
}

}  // namespace

std::vector<AccuracyCase> build_suite(std::size_t n, uint64_t seed) {
  std::vector<AccuracyCase> suite;
  for (Directions mode : {Directions::Unit, Directions::Given, Directions::Scaled}) {
    g_style = {mode, tools::SplitMix64{seed ^ 0x5ca1edd1ec7105ull}};
    for (AccuracyCase& c : build_style(n, seed)) {
      c.directions = mode;
      if (mode != Directions::Unit) c.name += std::string("/") + directions_name(mode);
      suite.push_back(std::move(c));
    }
  }
  g_style = {};
  return suite;
}

}  // namespace raypack::accuracy
