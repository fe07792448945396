// The sinks' potential flow against the analytic case: one sink far from the walls.
#include "world/tank/flow_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

}  // namespace
