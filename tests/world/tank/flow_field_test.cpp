// The sinks' potential flow against the analytic case: one sink far from the walls.
#include "world/tank/flow_field.hpp"
#include "world/tank/symmetric_amd.hpp"

#include <Eigen/SparseCholesky>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using swarmbuild::Cell;
using swarmbuild::tank::FlowField;
using swarmbuild::tank::Sink;
using swarmbuild::tank::TankBounds;
using swarmbuild::tank::Vec2;

constexpr double kStrength = 60;  // cm²/s
// A 61 x 61 cm tank with the sink's cell (0, 0) in its middle, 4 grid points per cm.
const TankBounds kBounds{-30, -30, 31, 31};
const Vec2 kSinkCentre(0.5, 0.5);
constexpr double kArea = 61.0 * 61.0;

FlowField solvedWithOneSink() {
  FlowField dut(kBounds, 4);
  dut.solve({}, {Sink{Cell{0, 0, 0}, kStrength}});
  return dut;
}

TEST(FlowFieldTest, RadialSpeedFallsAsOneOverR) {
  const FlowField dut = solvedWithOneSink();
  for (const double r : {2.0, 3.0, 4.0, 5.0}) {
    // The sink's 2-D point-sink field, -Q / (2 pi r), plus the return flow's own radial part
    // (a uniform source Q / A over the tank gives (Q / A) r / 2 near its centre).
    const double expected = -kStrength / (2 * std::numbers::pi * r) + kStrength / kArea * r / 2;
    for (int a = 0; a < 16; ++a) {
      const double theta = 2 * std::numbers::pi * a / 16 + 0.1;
      const Vec2 n(std::cos(theta), std::sin(theta));
      const Vec2 u = dut.velocity(kSinkCentre + r * n);
      EXPECT_NEAR(u.dot(n), expected, 0.03 * std::abs(expected)) << "r " << r << " angle " << a;
      EXPECT_NEAR(u.dot(Vec2(-n.y(), n.x())), 0, 0.03 * std::abs(expected));
    }
  }
}

TEST(FlowFieldTest, FluxRoundTheSinkIsItsStrength) {
  const FlowField dut = solvedWithOneSink();
  // Discrete conservation: the face fluxes out of a 7 x 7 cm box round the sink are exactly the
  // return flow inside minus the sink's strength.
  const double inside = 7.0 * 7.0;
  EXPECT_NEAR(dut.fluxOut(-3, -3, 4, 4), -kStrength + kStrength * inside / kArea, 1e-9);
  // A box that holds no sink carries only the return flow that wells up inside it.
  EXPECT_NEAR(dut.fluxOut(10, 10, 14, 12), kStrength * 8.0 / kArea, 1e-9);
  // The continuous integral of the interpolated velocity over a circle of radius 3 cm.
  const double r = 3;
  double flux = 0;
  constexpr int kPoints = 720;
  for (int a = 0; a < kPoints; ++a) {
    const double theta = 2 * std::numbers::pi * (a + 0.5) / kPoints;
    const Vec2 n(std::cos(theta), std::sin(theta));
    flux += dut.velocity(kSinkCentre + r * n).dot(n) * (2 * std::numbers::pi * r / kPoints);
  }
  const double expected = -kStrength + kStrength * std::numbers::pi * r * r / kArea;
  EXPECT_NEAR(flux, expected, 0.02 * kStrength);
}

TEST(FlowFieldTest, CubesAndWallsAreImpermeable) {
  FlowField dut(TankBounds{-5, -5, 7, 7}, 4);
  dut.solve({Cell{1, 0, 0}, Cell{1, 1, 0}}, {Sink{Cell{0, 0, 0}, kStrength}});
  EXPECT_EQ(dut.fluxOut(1, 0, 2, 2), 0.0);  // nothing crosses into the cubes
  EXPECT_EQ(dut.velocity(Vec2(1.5, 0.5)), Vec2::Zero());
  EXPECT_EQ(dut.fluxOut(-5, -5, 7, 7), 0.0);  // nor through the walls
  // Next to the cube's face the flow runs along it, not into it.
  const Vec2 u = dut.velocity(Vec2(0.9, 1.5));
  EXPECT_LT(std::abs(u.x()), 0.35 * u.norm());
  EXPECT_GT(u.norm(), 0.5);
}

TEST(FlowFieldTest, NoSinkNoFlow) {
  FlowField dut(TankBounds{0, 0, 10, 10}, 2);
  dut.solve({Cell{3, 3, 0}}, {});
  EXPECT_EQ(dut.velocity(Vec2(5.2, 1.7)), Vec2::Zero());
}

// A five-point Laplacian on an n x n grid with solid cells left out and its first fluid cell
// held, stored whole: the kind of matrix the flow field factorises.
Eigen::SparseMatrix<double> laplacianWithHoles(int n, int holeEvery) {
  std::vector<int> row(static_cast<std::size_t>(n) * n, -1);
  const auto solid = [&](int i, int j) { return (i * 7 + j * 3) % holeEvery == 0; };
  const auto inside = [&](int i, int j) { return i >= 0 && j >= 0 && i < n && j < n; };
  int count = 0;
  bool held = false;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (solid(i, j)) continue;
      if (!held) {
        held = true;
        continue;
      }
      row[static_cast<std::size_t>(j) * n + i] = count++;
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int r = row[static_cast<std::size_t>(j) * n + i];
      if (r == -1) continue;
      double diagonal = 0;
      const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int a = i + di[d], b = j + dj[d];
        if (!inside(a, b) || solid(a, b)) continue;
        diagonal += 1;
        const int c = row[static_cast<std::size_t>(b) * n + a];
        if (c != -1) triplets.emplace_back(r, c, -1.0);
      }
      triplets.emplace_back(r, r, diagonal);
    }
  }
  Eigen::SparseMatrix<double> a(count, count);
  a.setFromTriplets(triplets.begin(), triplets.end());
  return a;
}

TEST(SymmetricAmdOrderingTest, SameOrderingAndSameBitsAsEigensAmd) {
  for (const int holeEvery : {5, 11, 1000}) {
    const Eigen::SparseMatrix<double> a = laplacianWithHoles(30, holeEvery);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> stock(a);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                          swarmbuild::tank::SymmetricAmdOrdering<int>>
        dut(a);
    ASSERT_EQ(stock.info(), Eigen::Success);
    ASSERT_EQ(dut.info(), Eigen::Success);
    EXPECT_EQ(dut.permutationP().indices(), stock.permutationP().indices()) << holeEvery;
    Eigen::VectorXd rhs(a.rows());
    for (Eigen::Index k = 0; k < rhs.size(); ++k) rhs[k] = std::sin(0.37 * static_cast<double>(k));
    const Eigen::VectorXd x = dut.solve(rhs), expected = stock.solve(rhs);
    // Bit for bit, not within a tolerance: the tank's physics is chaotic.
    for (Eigen::Index k = 0; k < x.size(); ++k) ASSERT_EQ(x[k], expected[k]) << holeEvery;
  }
}

}  // namespace
