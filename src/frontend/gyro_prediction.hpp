// Rotation between two frames from the gyroscope, and where it moves image points. Seeding KLT
// with the rotation-compensated position lets tracks survive fast turns that exceed the pyramid's
// capture range (translation is ignored: at 20 Hz its image motion is small next to rotation's).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "camera/camera_model.hpp"
#include "core/time.hpp"
#include "core/types.hpp"

namespace dsvio::frontend {

// R_IcurToIprev: the body rotation from t_prev_ns to t_cur_ns (IMU clock), integrating the gyro
// rates minus bias_radps (linearly interpolated between samples, held constant beyond the
// first/last sample) with the SO(3) exponential. `samples` must be time ordered; it may extend
// beyond the interval. An empty list gives identity.
Eigen::Matrix3d integrateGyro(const std::vector<ImuSample>& samples, TimeNs t_prev_ns,
                              TimeNs t_cur_ns,
                              const Eigen::Vector3d& bias_radps = Eigen::Vector3d::Zero());

// Camera rotation R_CprevToCcur for a camera rigidly mounted with rotation R_CtoI.
Eigen::Matrix3d cameraRotation(const Eigen::Matrix3d& R_IcurToIprev, const Eigen::Matrix3d& R_CtoI);

// Pixel where a point at infinity seen along ray_prev (core/feature_ray.hpp) appears after the
// camera rotates by R_CprevToCcur (K·R·K⁻¹ on undistorted coordinates, redistorted). nullopt when
// the point turns out of the field of view (for a ray on the plane: beyond ~84° off the axis).
std::optional<Eigen::Vector2d> predictPixel(const CameraModel& camera,
                                            const Eigen::Matrix3d& R_CprevToCcur,
                                            const Eigen::Vector3d& ray_prev);

// The same for the point depth_m * ray_prev when the camera also moves by p_CprevinCcur: the
// projection of R·(depth·ray) + p.
std::optional<Eigen::Vector2d> predictPixel(const CameraModel& camera,
                                            const Eigen::Matrix3d& R_CprevToCcur,
                                            const Eigen::Vector3d& p_CprevinCcur,
                                            const Eigen::Vector3d& ray_prev, double depth_m);

}  // namespace dsvio::frontend
