#include "core/feature_ray.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "common/numeric_jacobian.hpp"

namespace dsvio {
namespace {

// Unit direction at angle theta from the optical axis, azimuth phi.
Eigen::Vector3d direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

constexpr double kDeg = M_PI / 180.0;

TEST(FeatureRay, PlaneWithinSixtyDegreesUnitBeyond) {
  const Eigen::Vector3d in = rayFromDirection(3.0 * direction(59.0 * kDeg, 0.4));
  EXPECT_TRUE(isPlaneRay(in));
  EXPECT_EQ(in.z(), 1.0);
  const Eigen::Vector3d d = direction(59.0 * kDeg, 0.4);
  EXPECT_NEAR((in.head<2>() - d.head<2>() / d.z()).norm(), 0.0, 1e-15);
  // Plane coordinates of any ray within 60°, a unit one included; none beyond.
  EXPECT_NEAR((*planeCoordinates(d) - in.head<2>()).norm(), 0.0, 1e-15);
  EXPECT_FALSE(planeCoordinates(direction(61.0 * kDeg, 0.4)));
  for (const double theta_deg : {61.0, 90.0, 120.0, 175.0}) {
    const Eigen::Vector3d out = rayFromDirection(2.0 * direction(theta_deg * kDeg, -1.1));
    EXPECT_FALSE(isPlaneRay(out)) << theta_deg;
    EXPECT_NEAR(out.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::acos(out.z()), theta_deg * kDeg, 1e-12);
  }
}

TEST(FeatureRay, TangentBasisIsOrthonormalAndPerpendicular) {
  const std::vector<Eigen::Vector3d> bearings = {
      Eigen::Vector3d::UnitX(),     Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 0, -1),
      direction(100.0 * kDeg, 2.0), direction(0.3, -0.2),     direction(170.0 * kDeg, 0.0)};
  for (const Eigen::Vector3d& b : bearings) {
    const Eigen::Matrix<double, 3, 2> B = tangentBasis(b);
    EXPECT_MATRIX_NEAR(B.transpose() * B, Eigen::Matrix2d::Identity(), 1e-15);
    EXPECT_MATRIX_NEAR(B.transpose() * b, Eigen::Vector2d::Zero(), 1e-15);
  }
}

TEST(FeatureRay, PlaneChartIsTheNormalizedResidual) {
  const Eigen::Vector3d ray(0.2, -0.1, 1.0);
  const Eigen::Vector3d p(0.9, -0.3, 4.0);
  const auto r = rayResidual(ray, p);
  ASSERT_TRUE(r);
  EXPECT_MATRIX_NEAR(*r, Eigen::Vector2d(0.2 - 0.9 / 4.0, -0.1 + 0.3 / 4.0), 1e-16);
  EXPECT_FALSE(rayResidual(ray, Eigen::Vector3d(0.1, 0.0, -1.0)));
}

TEST(FeatureRay, TangentChartMeasuresTheAngle) {
  // A point turned by a small angle delta off the measured bearing: |r| = sin(delta).
  const Eigen::Vector3d b = direction(110.0 * kDeg, 0.7);
  const Eigen::Vector3d axis = b.cross(Eigen::Vector3d(0.3, 0.9, -0.1)).normalized();
  for (const double delta : {1e-4, 2e-3, 0.05}) {
    const Eigen::Vector3d p = 5.0 * (Eigen::AngleAxisd(delta, axis) * b);
    const auto r = rayResidual(b, p);
    ASSERT_TRUE(r);
    EXPECT_NEAR(r->norm(), std::sin(delta), 1e-12);
  }
  EXPECT_MATRIX_NEAR(*rayResidual(b, 3.0 * b), Eigen::Vector2d::Zero(), 1e-15);
  EXPECT_FALSE(rayResidual(b, -3.0 * b));  // behind along the ray
  EXPECT_NEAR(depthAlongRay(b, 3.0 * b), 3.0, 1e-14);
}

TEST(FeatureRay, JacobiansMatchFiniteDifferencesInBothCharts) {
  for (const double theta_deg : {20.0, 55.0, 65.0, 89.0, 91.0, 100.0, 150.0}) {
    const Eigen::Vector3d d = direction(theta_deg * kDeg, 0.9);
    const Eigen::Vector3d ray = rayFromDirection(d);
    // The point a little off the ray, as a prediction is.
    const Eigen::Vector3d p = 4.0 * d + Eigen::Vector3d(0.02, -0.03, 0.01);
    Eigen::Matrix<double, 2, 3> H;
    ASSERT_TRUE(rayResidual(ray, p, &H)) << theta_deg;
    // r = z - h(p): H = ∂h/∂p = -∂r/∂p.
    const auto minus_r = [&](const Eigen::Vector3d& q) -> Eigen::Vector2d {
      return -*rayResidual(ray, q);
    };
    SCOPED_TRACE(theta_deg);
    EXPECT_MATRIX_NEAR(H, (test::numericJacobian<2, 3>(minus_r, p, 1e-6)), 1e-8);
  }
}

}  // namespace
}  // namespace dsvio
