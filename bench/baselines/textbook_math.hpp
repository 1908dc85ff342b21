// The textbook design's vector and matrix types, after Scratchapixel's
// geometry lesson: AoS Vec3f and a row-major 4x4 matrix acting on row vectors.
#pragma once

#include <cmath>
#include <utility>

namespace raypack::bench::textbook {

struct Vec3f {
  float x = 0.f, y = 0.f, z = 0.f;
  Vec3f() = default;
  Vec3f(float xx, float yy, float zz) : x(xx), y(yy), z(zz) {}
  explicit Vec3f(float v) : x(v), y(v), z(v) {}
  Vec3f operator+(const Vec3f& v) const { return {x + v.x, y + v.y, z + v.z}; }
  Vec3f operator-(const Vec3f& v) const { return {x - v.x, y - v.y, z - v.z}; }
  Vec3f operator-() const { return {-x, -y, -z}; }
  Vec3f operator*(float s) const { return {x * s, y * s, z * s}; }
  Vec3f operator*(const Vec3f& v) const { return {x * v.x, y * v.y, z * v.z}; }
  Vec3f& operator+=(const Vec3f& v) { return *this = *this + v; }
  float dot(const Vec3f& v) const { return x * v.x + y * v.y + z * v.z; }
  Vec3f cross(const Vec3f& v) const { return {y * v.z - z * v.y, z * v.x - x * v.z, x * v.y - y * v.x}; }
  float length() const { return std::sqrt(dot(*this)); }
  Vec3f normalized() const {
    const float len2 = dot(*this);
    if (len2 > 0.f) {
      const float inv = 1.f / std::sqrt(len2);
      return {x * inv, y * inv, z * inv};
    }
    return *this;
  }
};

/// Row-major; points and directions are row vectors multiplied on the left
/// (p' = p·M), so the translation sits in the last row, as in the lesson.
struct Matrix44f {
  float m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

  static Matrix44f translation(const Vec3f& t) {
    Matrix44f r;
    r.m[3][0] = t.x, r.m[3][1] = t.y, r.m[3][2] = t.z;
    return r;
  }

  Vec3f mult_vec_matrix(const Vec3f& s) const {
    const float a = s.x * m[0][0] + s.y * m[1][0] + s.z * m[2][0] + m[3][0];
    const float b = s.x * m[0][1] + s.y * m[1][1] + s.z * m[2][1] + m[3][1];
    const float c = s.x * m[0][2] + s.y * m[1][2] + s.z * m[2][2] + m[3][2];
    const float w = s.x * m[0][3] + s.y * m[1][3] + s.z * m[2][3] + m[3][3];
    return {a / w, b / w, c / w};
  }

  Vec3f mult_dir_matrix(const Vec3f& s) const {
    return {s.x * m[0][0] + s.y * m[1][0] + s.z * m[2][0], s.x * m[0][1] + s.y * m[1][1] + s.z * m[2][1],
            s.x * m[0][2] + s.y * m[1][2] + s.z * m[2][2]};
  }

  /// Gauss-Jordan elimination with partial pivoting (the lesson's inverse()).
  Matrix44f inverse() const {
    Matrix44f a = *this, inv;
    for (int c = 0; c < 4; ++c) {
      int pivot = c;
      for (int r = c + 1; r < 4; ++r)
        if (std::fabs(a.m[r][c]) > std::fabs(a.m[pivot][c])) pivot = r;
      if (a.m[pivot][c] == 0.f) return Matrix44f();  // singular: not reached for spheres
      std::swap(a.m[c], a.m[pivot]);
      std::swap(inv.m[c], inv.m[pivot]);
      const float d = a.m[c][c];
      for (int k = 0; k < 4; ++k) a.m[c][k] /= d, inv.m[c][k] /= d;
      for (int r = 0; r < 4; ++r) {
        if (r == c) continue;
        const float f = a.m[r][c];
        for (int k = 0; k < 4; ++k) a.m[r][k] -= f * a.m[c][k], inv.m[r][k] -= f * inv.m[c][k];
      }
    }
    return inv;
  }
};

}  // namespace raypack::bench::textbook
