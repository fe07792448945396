#pragma once

#include "maps/cell.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace swarmbuild::tank {

/// A point of the tank's floor, cm (cell (x, y) covers [x, x+1] x [y, y+1]).
using Vec2 = Eigen::Vector2d;

/// The rectangle of the tank's floor inside its walls, cm.
struct TankBounds {
  double xMin = 0;
  double yMin = 0;
  double xMax = 1;
  double yMax = 1;

  double width() const { return xMax - xMin; }
  double height() const { return yMax - yMin; }
  Vec2 centre() const { return {(xMin + xMax) / 2, (yMin + yMax) / 2}; }
};

/// An open sink: the floor of cell `cell` draws `strength` cm²/s (2-D flow per unit depth).
struct Sink {
  Cell cell;
  double strength = 0;
};

/// The mean flow the open sinks draw: potential flow u = grad(phi) on a grid of `resolution`
/// points per cm, with the tank walls and the structure's cubes impermeable. Each sink removes
/// its strength uniformly over its cell's square; the water it removes returns to the layer
/// uniformly over the whole fluid area (the paper's pump brings it back from above, through
/// the jet), so the Neumann problem is balanced. Solved by finite volumes (one unknown per
/// fluid grid cell, five-point Laplacian) with Eigen's sparse LDLT. Not thread safe to solve;
/// velocity() may be called from many threads once solved.
class FlowField {
 public:
  /// A field of zero velocity over `bounds` (whose sides must be whole cm).
  FlowField(const TankBounds& bounds, int resolution);
  ~FlowField();
  FlowField(FlowField&&) noexcept;
  FlowField& operator=(FlowField&&) noexcept;

  /// Solves again for these cubes (impermeable) and open sinks. A sink on a cube draws nothing.
  /// A pocket of fluid that the walls and cubes close off gets no flow. The matrix depends on
  /// the cubes only: while they stay the same, its factorisation is kept and only the sinks'
  /// right-hand side is solved again (the same numbers as a fresh factorisation).
  void solve(const std::vector<Cell>& cubes, const std::vector<Sink>& sinks);

  /// Factorisations of the flow matrix made so far (a figure for the benchmarks).
  int factorisations() const { return factorisations_; }

  /// Fluid velocity at point p, cm/s: bilinear between grid-cell centres; zero outside the
  /// tank and inside cubes.
  Vec2 velocity(const Vec2& p) const;

  /// The discrete flux out of the grid-aligned rectangle [x0, x1] x [y0, y1] (cm, on grid
  /// lines), cm²/s: the sum of the face fluxes across its sides. Conservation makes it equal
  /// to the sources inside minus the sinks inside.
  double fluxOut(double x0, double y0, double x1, double y1) const;

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double spacing() const { return h_; }

 private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }
  bool fluid(int i, int j) const {
    return i >= 0 && j >= 0 && i < nx_ && j < ny_ && solid_[index(i, j)] == 0;
  }
  /// The pockets, unknowns and factorised matrix of the current solid cells, into factor_.
  void factorise(const std::vector<Cell>& cubes);
  /// Velocity through the face between (i, j) and its +x (axis 0) or +y (axis 1) neighbour.
  double faceVelocity(int i, int j, int axis) const;

  struct Factor;

  TankBounds bounds_;
  double h_;
  int nx_;
  int ny_;
  std::vector<char> solid_;
  std::vector<double> phi_;
  std::vector<Vec2> centreVelocity_;
  std::vector<Cell> factoredCubes_;  ///< The cubes `factor_` was made for.
  std::unique_ptr<Factor> factor_;   ///< Null until the first solve with a sink.
  int factorisations_ = 0;
};

}  // namespace swarmbuild::tank
