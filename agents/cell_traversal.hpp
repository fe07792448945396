#pragma once

#include "maps/cell.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace swarmbuild {

/// Cell (x, y, z) is the closed cube [x - 1/2, x + 1/2] x [y - 1/2, y + 1/2] x [z - 1/2, z + 1/2];
/// points are in cells, cell centres at integer coordinates.
///
/// How far (in cells, along each axis) a cube is grown before it is tested against a segment.
/// Floating-point rounding is orders of magnitude smaller, so a cube that the exact segment
/// touches, even at a single edge or corner point, is always reported; a cube reported but not
/// touched lies within this distance of the segment.
inline constexpr double kTouchTolerance = 1e-9;

/// Calls `visit(Cell c, double tEnter)` for every cell whose closed cube the closed segment from
/// `a` to `b` touches (the supercover: exact 3-D voxel traversal, every cell around an edge or
/// corner that the segment passes exactly through included), each cell once. `tEnter` in
/// [0, 1] is where the segment first touches the (grown) cube, as a fraction of the way from a
/// to b. Cells come in slab order (by x, then y, then z, each in the direction of travel), not
/// sorted by tEnter. Stops as soon as `visit` returns false and then returns false; returns
/// true when every cell was visited. a == b visits the cells holding that point. Coordinates
/// must be finite and within +-2^30. Allocation-free; thread safe.
template <class Visitor>
bool forEachCellTouched(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Visitor&& visit) {
  const Eigen::Vector3d d = b - a;
  // The parameter interval (within [tLo, tHi]) where coordinate `axis` lies in cell k's grown
  // slab; false when empty.
  const auto slab = [&](int axis, int64_t k, double tLo, double tHi, double& outLo, double& outHi) {
    const double lo = static_cast<double>(k) - 0.5 - kTouchTolerance;
    const double hi = static_cast<double>(k) + 0.5 + kTouchTolerance;
    if (d[axis] == 0.0) {
      if (a[axis] < lo || a[axis] > hi) return false;
      outLo = tLo;
      outHi = tHi;
      return true;
    }
    double t0 = (lo - a[axis]) / d[axis];
    double t1 = (hi - a[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    outLo = std::max(tLo, t0);
    outHi = std::min(tHi, t1);
    return outLo <= outHi;
  };
  // The cells along `axis` whose grown slab the coordinate reaches for t in [tLo, tHi], in the
  // direction of travel: first, last and step.
  const auto range = [&](int axis, double tLo, double tHi, int64_t& first, int64_t& last,
                         int64_t& step) {
    double p0 = a[axis] + tLo * d[axis];
    double p1 = a[axis] + tHi * d[axis];
    const bool down = p1 < p0;
    if (down) std::swap(p0, p1);
    int64_t kLo = static_cast<int64_t>(std::ceil(p0 - 0.5 - kTouchTolerance));
    int64_t kHi = static_cast<int64_t>(std::floor(p1 + 0.5 + kTouchTolerance));
    first = down ? kHi : kLo;
    last = down ? kLo : kHi;
    step = down ? -1 : 1;
  };
  int64_t x0, x1, xs;
  range(0, 0.0, 1.0, x0, x1, xs);
  for (int64_t kx = x0;; kx += xs) {
    double txLo, txHi;
    if (slab(0, kx, 0.0, 1.0, txLo, txHi)) {
      int64_t y0, y1, ys;
      range(1, txLo, txHi, y0, y1, ys);
      for (int64_t ky = y0;; ky += ys) {
        double tyLo, tyHi;
        if (slab(1, ky, txLo, txHi, tyLo, tyHi)) {
          int64_t z0, z1, zs;
          range(2, tyLo, tyHi, z0, z1, zs);
          for (int64_t kz = z0;; kz += zs) {
            double tzLo, tzHi;
            if (slab(2, kz, tyLo, tyHi, tzLo, tzHi)) {
              const Cell c{static_cast<int32_t>(kx), static_cast<int32_t>(ky),
                           static_cast<int32_t>(kz)};
              if (!visit(c, tzLo)) return false;
            }
            if (kz == z1) break;
          }
        }
        if (ky == y1) break;
      }
    }
    if (kx == x1) break;
  }
  return true;
}

/// Every cell the closed segment from a to b touches (forEachCellTouched), in canonical cell
/// order.
inline std::vector<Cell> cellsTouched(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  std::vector<Cell> cells;
  forEachCellTouched(a, b, [&](Cell c, double) {
    cells.push_back(c);
    return true;
  });
  std::sort(cells.begin(), cells.end());
  return cells;
}

/// The centre of a cell, in cells.
inline Eigen::Vector3d centre(Cell c) {
  return {static_cast<double>(c.x), static_cast<double>(c.y), static_cast<double>(c.z)};
}

}  // namespace swarmbuild
