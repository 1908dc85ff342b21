// The parts built-in and zoo scenes are made of: a sphere, a camera and a
// distant light from their numbers.
#pragma once

#include <cstdint>

#include "raypack/raypack.hpp"

namespace raypack::tools {

inline Sphere make_sphere(float x, float y, float z, float r, float ar = kDefaultAlbedo, float ag = kDefaultAlbedo,
                          float ab = kDefaultAlbedo) {
  Sphere s;
  s.center[0] = x, s.center[1] = y, s.center[2] = z;
  s.radius = r;
  s.albedo[0] = ar, s.albedo[1] = ag, s.albedo[2] = ab;
  return s;
}

/// A camera at (px, py, pz) looking at (tx, ty, tz), 1024x768 unless told.
inline Camera make_camera(float px, float py, float pz, float tx, float ty, float tz, float vfov, uint32_t width = 1024,
                          uint32_t height = 768) {
  Camera c;
  c.pos[0] = px, c.pos[1] = py, c.pos[2] = pz;
  c.look_at[0] = tx, c.look_at[1] = ty, c.look_at[2] = tz;
  c.vfov_deg = vfov;
  c.width = width, c.height = height;
  return c;
}

inline DistantLight make_light(float dx, float dy, float dz, float intensity) {
  DistantLight l;
  l.direction[0] = dx, l.direction[1] = dy, l.direction[2] = dz;
  l.intensity = intensity;
  return l;
}

}  // namespace raypack::tools
