// A feature's direction in a camera frame: the unit of observation between the frontend and the
// estimator, for every lens up to and beyond 90° off the optical axis.
//
// Within 60° of the axis a ray is kept on the normalized plane, (x, y, 1), and measured there:
//   z - h(p) = (x, y) - (X/Z, Y/Z),
// the pinhole's own coordinates, where a pixel's noise is nearly uniform. Beyond (fisheye,
// double-sphere, ... rims) the plane stretches a pixel's noise by 1/cos²θ radially and ends at
// 90°, so the ray is a unit bearing b measured on its tangent plane:
//   z - h(p) = Bᵀ b - Bᵀ p/|p| = -Bᵀ p/|p|,   B an orthonormal basis of b's tangent plane,
// in radians (the plane's units at the axis; for an equidistant lens exact radially). The chart
// is chosen from the measured ray alone, so a prediction, its Jacobian and every relinearization
// of the same observation use the same one.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace dsvio {

// cos 60°: the smallest z of a unit ray kept on the normalized plane.
inline constexpr double kRayPlaneMinZ = 0.5;

inline bool onNormalizedPlane(const Eigen::Vector3d& ray) {
  return ray.z() >= kRayPlaneMinZ * ray.norm();
}

// The seam's ray for a direction d (any positive scale): (x/z, y/z, 1) on the plane, else d/|d|.
Eigen::Vector3d rayFromDirection(const Eigen::Vector3d& d);

// The normalized-plane coordinates of a ray on the plane.
inline Eigen::Vector2d planePoint(const Eigen::Vector3d& ray) { return ray.head<2>() / ray.z(); }

// Jπ(p) of π(p) = (X/Z, Y/Z) at p (Z > 0).
Eigen::Matrix<double, 2, 3> normalizedProjectionJacobian(const Eigen::Vector3d& p);

// Orthonormal basis (columns) of the plane perpendicular to the unit vector b; deterministic.
Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& b);

// Depth of p_inC along the observed ray: Z on the plane, p·b beyond.
double depthAlongRay(const Eigen::Vector3d& ray, const Eigen::Vector3d& p_inC);

// z - h(p_inC) in the ray's chart, and ∂h/∂p_inC; nullopt when the point is not in front along
// the ray (depthAlongRay <= min_depth).
std::optional<Eigen::Vector2d> rayResidual(const Eigen::Vector3d& ray,
                                           const Eigen::Vector3d& p_inC,
                                           Eigen::Matrix<double, 2, 3>* H_wrt_p = nullptr,
                                           double min_depth = 0.0);

}  // namespace dsvio
