// A feature's direction in a camera frame: the unit of observation between the frontend and the
// estimator, for every lens up to and beyond 90° off the optical axis.
//
// The producer picks where a ray is measured, by how it writes it. A point of the normalized
// plane, (x, y, 1), is measured there:
//   z - h(p) = (x, y) - (X/Z, Y/Z),
// the pinhole's own coordinates, where its pixels' noise is nearly uniform (pinhole lenses within
// 60° of the axis). A unit bearing b (z < 1) is measured on its tangent plane:
//   z - h(p) = Bᵀ b - Bᵀ p/|p| = -Bᵀ p/|p|,   B an orthonormal basis of b's tangent plane,
// in radians (the plane's units at the axis): the chart of the wide lenses (fisheye, omni, double
// sphere, eucm), whose pixels are nearly uniform in angle while the plane stretches their noise
// by 1/cos²θ and ends at 90°. The chart goes with the observation, so a prediction, its Jacobian
// and every relinearization of it use the same one.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace dsvio {

// cos 60°: the plane holds directions with z >= kRayPlaneMinZ |d|.
inline constexpr double kRayPlaneMinZ = 0.5;

// The ray is measured on the normalized plane (written as (x, y, 1)).
inline bool isPlaneRay(const Eigen::Vector3d& ray) { return ray.z() == 1.0; }

// A pinhole lens's ray for a direction d (any positive scale): (x/z, y/z, 1) within 60° of the
// axis, d/|d| beyond.
Eigen::Vector3d rayFromDirection(const Eigen::Vector3d& d);

// (X/Z, Y/Z) of a ray within 60° of the axis, whichever its chart: for the parts that work on the
// normalized plane (the start, stillness, keyframe parallax, the frontend's motion check).
std::optional<Eigen::Vector2d> planeCoordinates(const Eigen::Vector3d& ray);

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
