// Correct rounding of the method `precise` on a stream ray as the caller gave
// it: after the nearest hit of a packet is found, the winner's root is
// computed again in double from the caller's floats with a bound on its
// error; where the bound does not separate it from the midpoint between two
// floats (or from the ray's tnear, which picks the root), exact sign tests in
// __float128 decide (rare: about the bound over an ulp of the rays).
#pragma once

#include <algorithm>
#include <cmath>

#include "../packet.hpp"
#include "precise.hpp"
#include "sphere_lanes.hpp"

namespace raypack::RAYPACK_ISA {

namespace rounding {

/// Which side of m the root lies on, from signs computed in __float128:
/// P(m) = |f + m d|² - r² (negative between the roots) and S(m) = d·(f + m d)
/// (negative before the vertex t = -b/a). +1: the root is above m, -1: below,
/// 0: the signs are too close to zero for quad to tell (m is the root, or the
/// roots touch), and the caller keeps what it has.
inline int root_side(const float o[3], const float d[3], const float c[3], float radius, bool near_root, double m) {
  using Q = __float128;
  Q p = -Q(radius) * Q(radius), s = 0, p_scale = Q(radius) * Q(radius), s_scale = 0;
  for (int k = 0; k < 3; ++k) {
    // o - c is exact in quad but for exponents 89 apart; m·d (25 by 24 bits) always.
    const Q f = Q(o[k]) - Q(c[k]), md = Q(m) * Q(d[k]);
    const Q g = f + md;
    const Q mag = (f < 0 ? -f : f) + (md < 0 ? -md : md);
    p += g * g, s += Q(d[k]) * g;
    p_scale += mag * mag, s_scale += (d[k] < 0 ? -Q(d[k]) : Q(d[k])) * mag;
  }
  // Each quad operation errs by 2^-113 of the magnitudes; 2^-104 covers them.
  const Q p_err = p_scale * Q(0x1p-104), s_err = s_scale * Q(0x1p-104);
  const int p_sign = p > p_err ? 1 : p < -p_err ? -1 : 0;
  const int s_sign = s > s_err ? 1 : s < -s_err ? -1 : 0;
  if (near_root) {
    // The near root is above m iff m is before the vertex and outside the roots.
    if (s_sign > 0 || p_sign < 0) return -1;
    return s_sign < 0 && p_sign > 0 ? 1 : 0;
  }
  // The far root is above m iff m is before the vertex or between the roots.
  if (s_sign < 0 || p_sign < 0) return 1;
  return s_sign > 0 && p_sign > 0 ? -1 : 0;
}

inline float next_down(float v) { return -next_up(-v); }

/// The roots of one lane from coefficients in __float128 (f = o - c exact,
/// b = f·d and c = |f|² - r² to 2^-113), as doubles: within an ulp of the
/// float roots except near tangency. The packet's double roots start from f
/// rounded to double, which is no root at all where o and c are far apart in
/// exponent and the ray grazes (0 / 0 when f·d and |f|² - r² round to zero).
inline void quad_roots(const float o[3], const float d[3], const float c[3], float radius, double* near_t,
                       double* far_t) {
  using Q = __float128;
  Q a = 0, b = 0, f2 = 0;
  for (int k = 0; k < 3; ++k) {
    const Q f = Q(o[k]) - Q(c[k]);
    a += Q(d[k]) * Q(d[k]), b += f * Q(d[k]), f2 += f * f;
  }
  const Q c2 = f2 - Q(radius) * Q(radius);
  const Q disc = b * b - a * c2;
  const double root = std::sqrt(disc > 0 ? double(disc) : 0.0);
  const double big = -(double(b) + std::copysign(root, double(b)));
  if (big == 0.0) {  // b = 0 and no positive discriminant: the vertex, t = 0
    *near_t = *far_t = 0.0;
    return;
  }
  const double q = big / double(a), t0 = double(c2) / big;
  *near_t = std::min(q, t0), *far_t = std::max(q, t0);
}

/// The correctly rounded root of one lane: which root (tnear decides), then
/// from a candidate within an ulp (quad_roots) one float at a time while the
/// root lies beyond the midpoint to the next float.
inline float rounded_root(const float o[3], const float d[3], const float c[3], float radius, float t_lo) {
  const bool near_root = root_side(o, d, c, radius, true, double(t_lo)) >= 0;
  double near_t, far_t;
  quad_roots(o, d, c, radius, &near_t, &far_t);
  float t = float(near_root ? near_t : far_t);
  for (int step = 0; step < 8 && std::isfinite(t); ++step) {
    const float up = next_up(t);
    if (root_side(o, d, c, radius, near_root, 0.5 * (double(t) + double(up))) <= 0) break;
    t = up;
  }
  for (int step = 0; step < 8 && std::isfinite(t); ++step) {
    const float down = next_down(t);
    if (root_side(o, d, c, radius, near_root, 0.5 * (double(t) + double(down))) >= 0) break;
    t = down;
  }
  return t;
}

}  // namespace rounding

/// A bound on the error of PreciseMethod::roots from exact floats (u =
/// 2^-53, F = Σ|f_i| >= |f|, L = Σ|d_i| >= |d|, R = r), twice the sum of:
/// f = o - c within u·F; b = f·d within 5u·F·L; disc = r² - |perp|² within
/// 32u·(F·R + R²) + 512u²·F² (perp's error is first order only across the
/// ray, and |perp| <= R on a hit); root = sqrt(a·disc) moves by at most
/// min(ΔX / root, sqrt(ΔX)) <= 2ΔX / (root + sqrt(ΔX)) for ΔX the error of
/// a·disc; big = -(b ± root) has no cancellation; q = big / a and t0 = c / big
/// add their relative errors (c = |f|² - r² within 8u·F²).
template <class D>
struct RootBound {
  D t, err;     ///< the chosen root and its bound
  D near_err;   ///< the bound of the near root (which root tnear picks)
  D near_t;
};

template <class D>
RAYPACK_HOT_INLINE RootBound<D> bounded_root(const PreciseMethod::Origin<D>& o, const Vec3<D>& d, const D& radius,
                                             const D& t_lo) {
  using xsimd::abs;
  using xsimd::sqrt;
  const D u(0x1p-53);
  const D a = dot(d, d);
  const PreciseMethod::Roots<D> x = PreciseMethod::roots(o, d, a, D(1.0) / a, t_lo);
  const D f_sum = abs(o.f.x) + abs(o.f.y) + abs(o.f.z);
  const D d_sum = abs(d.x) + abs(d.y) + abs(d.z);
  const D err_b = D(5.0) * u * f_sum * d_sum;
  const D err_disc = D(32.0) * u * (f_sum * radius + radius * radius) + D(512.0) * u * u * f_sum * f_sum;
  const D x2 = x.root * x.root;
  const D err_x = D(1.01) * a * err_disc + D(6.0) * u * x2;
  const D err_root = D(2.0) * err_x / (x.root + sqrt(err_x)) + u * x.root;
  const D big = abs(x.big);
  const D rel_big = (err_b + err_root + u * big) / big;
  const D err_q = D(2.0) * abs(x.q) * (rel_big + D(4.0) * u);
  const D err_t0 = D(2.0) * abs(x.t0) * (D(8.0) * u * f_sum * f_sum / abs(o.f2_r2) + rel_big + D(2.0) * u);
  return {x.t, select(x.t == x.q, err_q, err_t0), select(x.near_t == x.q, err_q, err_t0), x.near_t};
}

/// t (float, in the caller packet's units) of the hit lanes replaced by the
/// correctly rounded root of their sphere on that ray. Lanes where the
/// double root is no root (inputs inside the band no precision decides) keep t.
template <class Lane>
inline void round_nearest_correctly(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const MaskOf<Lane>& hit,
                                    Lane& t) {
  using D = DoubleOf<Lane>;
  constexpr std::size_t kParts = DoubleLanes<Lane>::kParts;
  RootBound<D> bound[kParts];
  D roots[kParts];
  for (std::size_t part = 0; part < kParts; ++part) {
    const PreciseMethod::Origin<D> o = PreciseMethod::origin_of(r, s, part);
    bound[part] = bounded_root(o, PreciseMethod::double_parts(r.dir, part), double_part(s.radius, part),
                               double_part(r.tmin, part));
    roots[part] = bound[part].t;
  }
  const Lane rounded = from_double_parts<Lane>(roots);
  const Lane up = next_up(rounded), down = negate(next_up(negate(rounded)));
  D unsure[kParts];
  for (std::size_t part = 0; part < kParts; ++part) {
    const RootBound<D>& b = bound[part];
    const D mid = double_part(rounded, part);
    const D above = (double_part(up, part) + mid) * D(0.5) - b.t;
    const D below = b.t - (double_part(down, part) + mid) * D(0.5);
    using xsimd::abs;
    // NaN bounds (big or c zero) are unsure too: the comparisons fail.
    const auto sure = (above > b.err) && (below > b.err) && (abs(b.near_t - double_part(r.tmin, part)) > b.near_err);
    unsure[part] = select(sure, D(0.0), D(1.0));
  }
  const MaskOf<Lane> valid = rounded == rounded;
  t = select(hit && valid, rounded, t);
  const MaskOf<Lane> slow = hit && valid && (from_double_parts<Lane>(unsure) != Lane(0.f));
  if (!any(slow)) return;

  // The rare lanes, one at a time.
  constexpr std::size_t W = kWidth<Lane>;
  alignas(64) float v[11][W], tv[W], todo[W];
  const Lane* src[11] = {&r.org.x,    &r.org.y,    &r.org.z,    &r.dir.x, &r.dir.y, &r.dir.z,
                         &s.center.x, &s.center.y, &s.center.z, &s.radius, &r.tmin};
  for (int k = 0; k < 11; ++k) store(*src[k], v[k]);
  store(t, tv);
  store(select(slow, Lane(1.f), Lane(0.f)), todo);
  for (std::size_t l = 0; l < W; ++l) {
    if (todo[l] == 0.f) continue;
    const float o[3] = {v[0][l], v[1][l], v[2][l]}, d[3] = {v[3][l], v[4][l], v[5][l]};
    const float c[3] = {v[6][l], v[7][l], v[8][l]};
    tv[l] = rounding::rounded_root(o, d, c, v[9][l], v[10][l]);
  }
  t = load<Lane>(tv);
}

}  // namespace raypack::RAYPACK_ISA
