// An orthonormal pair across a unit axis, in double: the shadow grids' cell
// plane across a light (shadow/grid.cpp) and a ray group's slopes across its
// axis (stream_groups.hpp).
#pragma once

#include <cmath>

namespace raypack::detail {

/// u = a × e / |a × e| for e the coordinate axis farthest from `a` (so
/// |a × e| >= sqrt(2/3) and nothing cancels), and v = a × u. `a` is unit.
inline void basis_across(const double (&a)[3], double (&u)[3], double (&v)[3]) {
  int least = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(a[k]) < std::fabs(a[least])) least = k;
  double e[3] = {0.0, 0.0, 0.0};
  e[least] = 1.0;
  u[0] = a[1] * e[2] - a[2] * e[1], u[1] = a[2] * e[0] - a[0] * e[2], u[2] = a[0] * e[1] - a[1] * e[0];
  const double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (double& c : u) c /= len;
  v[0] = a[1] * u[2] - a[2] * u[1], v[1] = a[2] * u[0] - a[0] * u[2], v[2] = a[0] * u[1] - a[1] * u[0];
}

}  // namespace raypack::detail
