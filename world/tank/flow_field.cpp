#include "world/tank/flow_field.hpp"

#include "maps/error.hpp"
#include "world/tank/symmetric_amd.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace swarmbuild::tank {

FlowField::FlowField(const TankBounds& bounds, int resolution)
    : bounds_(bounds),
      h_(1.0 / resolution),
      nx_(static_cast<int>(std::lround(bounds.width() * resolution))),
      ny_(static_cast<int>(std::lround(bounds.height() * resolution))),
      solid_(static_cast<std::size_t>(nx_) * ny_, 0),
      phi_(solid_.size(), 0.0),
      centreVelocity_(solid_.size(), Vec2::Zero()) {
  SWARMBUILD_DEMAND(resolution >= 1 && nx_ >= 1 && ny_ >= 1, "a flow grid needs a positive size");
}

// What the cubes alone decide: the pockets of fluid, the unknowns and the factorised matrix.
struct FlowField::Factor {
  std::vector<std::vector<std::size_t>> pockets;  ///< Each pocket's cells, in search order.
  std::vector<int32_t> unknown;                   ///< Row of each grid cell, or -1.
  int32_t count = 0;
  // The flow matrix is stored whole and symmetric: its ordering needs no A^T + A (the same
  // permutation as Eigen's default AMDOrdering, so the same numbers).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, SymmetricAmdOrdering<int>> ldlt;
};

FlowField::~FlowField() = default;
FlowField::FlowField(FlowField&&) noexcept = default;
FlowField& FlowField::operator=(FlowField&&) noexcept = default;

void FlowField::solve(const std::vector<Cell>& cubes, const std::vector<Sink>& sinks) {
  const auto cellRange = [&](const Cell& c, int& i0, int& i1, int& j0, int& j1) {
    // Grid cells whose centres lie inside the lattice cell's square.
    i0 = static_cast<int>(std::ceil((c.x - bounds_.xMin) / h_ - 0.5));
    i1 = static_cast<int>(std::ceil((c.x + 1 - bounds_.xMin) / h_ - 0.5));
    j0 = static_cast<int>(std::ceil((c.y - bounds_.yMin) / h_ - 0.5));
    j1 = static_cast<int>(std::ceil((c.y + 1 - bounds_.yMin) / h_ - 0.5));
    i0 = std::max(i0, 0);
    j0 = std::max(j0, 0);
    i1 = std::min(i1, nx_);
    j1 = std::min(j1, ny_);
  };
  std::fill(solid_.begin(), solid_.end(), 0);
  for (const Cell& c : cubes) {
    int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
    cellRange(c, i0, i1, j0, j1);
    for (int j = j0; j < j1; ++j) {
      for (int i = i0; i < i1; ++i) solid_[index(i, j)] = 1;
    }
  }

  // Integrated sources per grid cell, cm²/s: the sinks, negative.
  std::vector<double> source(solid_.size(), 0.0);
  for (const Sink& s : sinks) {
    int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
    cellRange(s.cell, i0, i1, j0, j1);
    std::vector<std::size_t> open;
    for (int j = j0; j < j1; ++j) {
      for (int i = i0; i < i1; ++i) {
        if (fluid(i, j)) open.push_back(index(i, j));
      }
    }
    for (const std::size_t k : open) source[k] -= s.strength / static_cast<double>(open.size());
  }
  std::fill(phi_.begin(), phi_.end(), 0.0);
  if (!sinks.empty()) {
    if (!factor_ || cubes != factoredCubes_) factorise(cubes);
    const Factor& f = *factor_;
    // Each pocket is balanced on its own by the uniform return flow.
    for (const std::vector<std::size_t>& members : f.pockets) {
      double drawn = 0;
      for (const std::size_t k : members) drawn += source[k];
      for (const std::size_t k : members) source[k] -= drawn / static_cast<double>(members.size());
    }
    if (f.count > 0) {
      Eigen::VectorXd rhs(f.count);
      for (std::size_t k = 0; k < solid_.size(); ++k) {
        if (f.unknown[k] != -1) rhs[f.unknown[k]] = -source[k];
      }
      const Eigen::VectorXd x = f.ldlt.solve(rhs);
      for (std::size_t k = 0; k < solid_.size(); ++k) {
        if (f.unknown[k] != -1) phi_[k] = x[f.unknown[k]];
      }
    }
  }

  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      Vec2& u = centreVelocity_[index(i, j)];
      if (!fluid(i, j)) {
        u.setZero();
        continue;
      }
      u.x() = (faceVelocity(i - 1, j, 0) + faceVelocity(i, j, 0)) / 2;
      u.y() = (faceVelocity(i, j - 1, 1) + faceVelocity(i, j, 1)) / 2;
    }
  }
}

void FlowField::factorise(const std::vector<Cell>& cubes) {
  auto f = std::make_unique<Factor>();
  // Connected pockets of fluid (4-connected), each with one cell held at phi = 0 (the Neumann
  // problem fixes phi up to a constant; with the balance, the held cell's own equation then
  // holds by itself).
  constexpr int32_t kNone = -1;
  std::vector<int32_t> component(solid_.size(), kNone);
  std::vector<char> pinned(solid_.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < solid_.size(); ++start) {
    if (solid_[start] != 0 || component[start] != kNone) continue;
    const auto id = static_cast<int32_t>(f->pockets.size());
    pinned[start] = 1;
    std::vector<std::size_t>& members = f->pockets.emplace_back();
    stack.assign(1, start);
    component[start] = id;
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      members.push_back(k);
      const int i = static_cast<int>(k % nx_), j = static_cast<int>(k / nx_);
      const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        if (!fluid(i + di[d], j + dj[d])) continue;
        const std::size_t n = index(i + di[d], j + dj[d]);
        if (component[n] == kNone) {
          component[n] = id;
          stack.push_back(n);
        }
      }
    }
  }

  // Unknowns: every fluid cell but the held ones.
  f->unknown.assign(solid_.size(), kNone);
  for (std::size_t k = 0; k < solid_.size(); ++k) {
    if (solid_[k] == 0 && pinned[k] == 0) f->unknown[k] = f->count++;
  }
  if (f->count > 0) {
    // Finite volumes: the flux out of a cell through a face is (phi_j - phi_i) (the face's
    // velocity (phi_j - phi_i) / h times its length h), and the fluxes out sum to its source.
    // Filled column by column in compressed storage (what setFromTriplets would make, without
    // its sort): the matrix is symmetric, so column `row` holds row `row`'s entries, and the
    // unknowns run in grid order, so the neighbours below, left, right and above come sorted.
    Eigen::SparseMatrix<double> a(f->count, f->count);
    a.reserve(static_cast<Eigen::Index>(f->count) * 5);
    const int di[4] = {0, -1, 1, 0}, dj[4] = {-1, 0, 0, 1};
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        const int32_t row = f->unknown[index(i, j)];
        if (row == kNone) continue;
        a.startVec(row);
        double diagonal = 0;
        for (int d = 0; d < 4; ++d) diagonal += fluid(i + di[d], j + dj[d]) ? 1 : 0;
        for (int d = 0; d < 4; ++d) {
          if (d == 2) a.insertBack(row, row) = diagonal;
          if (!fluid(i + di[d], j + dj[d])) continue;
          const int32_t col = f->unknown[index(i + di[d], j + dj[d])];
          if (col != kNone) a.insertBack(col, row) = -1.0;
        }
      }
    }
    a.finalize();
    f->ldlt.compute(a);
    SWARMBUILD_DEMAND(f->ldlt.info() == Eigen::Success, "the flow matrix must factorise");
  }
  factor_ = std::move(f);
  factoredCubes_ = cubes;
  ++factorisations_;
}

double FlowField::faceVelocity(int i, int j, int axis) const {
  const int ni = axis == 0 ? i + 1 : i, nj = axis == 0 ? j : j + 1;
  if (!fluid(i, j) || !fluid(ni, nj)) return 0;
  return (phi_[index(ni, nj)] - phi_[index(i, j)]) / h_;
}

Vec2 FlowField::velocity(const Vec2& p) const {
  const double fx = (p.x() - bounds_.xMin) / h_ - 0.5, fy = (p.y() - bounds_.yMin) / h_ - 0.5;
  if (!(fx > -0.5 && fy > -0.5 && fx < nx_ - 0.5 && fy < ny_ - 0.5)) return Vec2::Zero();
  const int ci = static_cast<int>(std::floor(fx + 0.5)),
            cj = static_cast<int>(std::floor(fy + 0.5));
  if (!fluid(ci, cj)) return Vec2::Zero();
  const int i0 = static_cast<int>(std::floor(fx)), j0 = static_cast<int>(std::floor(fy));
  const double tx = fx - i0, ty = fy - j0;
  const auto at = [&](int i, int j) -> Vec2 {
    i = std::clamp(i, 0, nx_ - 1);
    j = std::clamp(j, 0, ny_ - 1);
    return centreVelocity_[index(i, j)];
  };
  return (1 - tx) * (1 - ty) * at(i0, j0) + tx * (1 - ty) * at(i0 + 1, j0) +
         (1 - tx) * ty * at(i0, j0 + 1) + tx * ty * at(i0 + 1, j0 + 1);
}

double FlowField::fluxOut(double x0, double y0, double x1, double y1) const {
  const int i0 = static_cast<int>(std::lround((x0 - bounds_.xMin) / h_));
  const int i1 = static_cast<int>(std::lround((x1 - bounds_.xMin) / h_));
  const int j0 = static_cast<int>(std::lround((y0 - bounds_.yMin) / h_));
  const int j1 = static_cast<int>(std::lround((y1 - bounds_.yMin) / h_));
  double flux = 0;
  for (int j = j0; j < j1; ++j) {
    flux += (faceVelocity(i1 - 1, j, 0) - faceVelocity(i0 - 1, j, 0)) * h_;
  }
  for (int i = i0; i < i1; ++i) {
    flux += (faceVelocity(i, j1 - 1, 1) - faceVelocity(i, j0 - 1, 1)) * h_;
  }
  return flux;
}

}  // namespace swarmbuild::tank
