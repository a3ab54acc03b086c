// The stereo KLT feature tracker (the S-MSCKF image processor, reworked): per stereo frame it
//   1. tracks the previous left features into the new left image with pyramidal KLT (reusing the
//      previous pyramid), seeded by the bias-corrected gyro rotation and the last measured
//      velocity at each track's stereo depth, confirmed by a backward track;
//   2. matches every left feature into the right image by KLT seeded from the calibrated stereo
//      geometry (at the track's last stereo depth; new corners at their cell's median depth or a
//      few nominal depths), gated by the epipolar constraint; the right image's histogram is
//      matched to the left's first, so a gain difference between the cameras does not matter;
//   3. measures the frame's rotation from the stereo tracks (robust 3D-2D Gauss-Newton from the
//      gyro's), which updates the gyro bias estimate, and rejects temporal outliers with a
//      two-point RANSAC per camera using it;
//   4. caps crowded cells, continues over-long tracks under fresh ids, and tops up thin grid
//      cells with FAST corners, which get fresh, monotonically increasing ids.
// Output: FeatureMeasurements as undistorted rays of C0 and C1 (core/feature_ray.hpp), by id.
// When the right image is absent or unusable (right_camera_check.hpp) the frame is monocular:
// the left features are tracked and topped up as usual but not matched into the right image, the
// rotation is the gyro's and the RANSAC runs on cam0 alone; the output's observations then have no
// ray1 (has_ray1 false). Tracks are matched into the right image again when it is usable again.
// Deterministic: the same frames and IMU samples give bit-identical measurements.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "camera/camera_model.hpp"
#include "camera/rig_calibration.hpp"
#include "core/feature_measurements.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "frontend/klt.hpp"
#include "frontend/right_camera_check.hpp"
#include "frontend/stereo_geometry.hpp"
#include "frontend/tracker_config.hpp"

namespace dsvio::frontend {

// What happened to the features in one frame (for statistics and debugging).
struct FrameStats {
  TimeNs t_ns = 0;
  int previous = 0;          // features output by the previous frame
  int temporal_tracked = 0;  // of those, tracked into this left image (KLT + backward check)
  // Why the others were lost (diagnostics; they sum to previous - temporal_tracked):
  int klt_lost = 0;      // KLT did not converge or ended within the image border
  int outside_lost = 0;  // ... of which: the point left the image (ended outside the border)
  int fb_rejected = 0;   // converged, but tracking back did not return to the start
  int stereo_lost = 0;   // tracked features whose right match failed
  int ransac_rejected = 0;
  bool rotation_refined = false;  // the frame's rotation was measured from the tracks
  int pruned = 0;                 // dropped by the per-cell cap or as duplicates
  int renewed = 0;                // continued under a fresh id (max_track_length)
  int detected = 0;               // new corners tried in the right image
  int stereo_attempted = 0;       // tracked + new features tried in the right image
  int stereo_matched = 0;         // of those, matched and within the epipolar threshold
  int output = 0;
  RightImageState right_image = RightImageState::kUsable;  // not kUsable: a monocular frame
  // Wall time of the stages [ms] (diagnostics only; never affects results).
  double preprocess_ms = 0, pyramid_ms = 0, temporal_ms = 0, stereo_ms = 0, ransac_ms = 0,
         detect_ms = 0;
};

class StereoTracker {
 public:
  // Fails on an invalid configuration or calibration.
  static Expected<StereoTracker> create(const StereoRigCalibration& rig,
                                        const TrackerConfig& config);

  // Processes one stereo frame. `imu` holds the IMU samples that arrived since the previous call
  // (any overlap with earlier calls is ignored); they need to cover the time between the two
  // frames for the gyro prediction, which otherwise degrades to no rotation. Errors (image missing,
  // of the wrong size, or not after the previous frame) leave the tracker unchanged. Images without
  // texture give an empty measurement.
  Expected<FeatureMeasurements> track(const StereoImages& images,
                                      const std::vector<ImuSample>& imu);

  const FrameStats& lastStats() const { return stats_; }
  const TrackerConfig& config() const { return config_; }
  // Current gyro bias estimate in I [rad/s] (zero unless refine_rotation and gyro_bias_gain > 0).
  const Eigen::Vector3d& gyroBias() const { return gyro_bias_radps_; }
  // Ends every track; the next frame starts from detection (ids keep increasing).
  void reset();

 private:
  struct Track {
    std::uint64_t id = 0;
    cv::Point2f uv0, uv1;  // distorted pixels in the left and right images
    Eigen::Vector3d ray0 = Eigen::Vector3d::UnitZ();  // undistorted rays (core/feature_ray.hpp)
    Eigen::Vector3d ray1 = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d prev_ray0 = Eigen::Vector3d::UnitZ();  // the same in the previous frame
    Eigen::Vector3d prev_ray1 = Eigen::Vector3d::UnitZ();
    double depth_m = 0.0;       // stereo point p_C0 = depth_m * ray0 (0: unknown)
    double prev_depth_m = 0.0;  // the same in the previous frame
    int length = 0;             // frames observed
    bool has_ray1 = true;       // matched into the current right image (ray1, uv1 valid)
    bool prev_has_ray1 = true;  // the same in the previous frame
  };

  StereoTracker(const StereoRigCalibration& rig, const TrackerConfig& config);
  void bufferImu(const std::vector<ImuSample>& imu);
  Eigen::Matrix3d gyroRotation(TimeNs t_prev, TimeNs t_cur) const;
  // Tracks into the new left image seeded by the rotation R_C0 and, for tracks with a depth, the
  // translation p_C0 (nullopt: rotation only).
  std::vector<Track> trackTemporal(const Pyramid& left_pyr, const Eigen::Matrix3d& R_C0,
                                   const std::optional<Eigen::Vector3d>& p_C0,
                                   const cv::Size& size);
  struct StereoSeed {
    double depth_m;  // the right-image guess is the left point at this depth
    int levels;      // pyramid levels of the KLT attempt
  };
  // Matches tracks (ray0/uv0 current) into the right image, trying seeds[i] in order for track i;
  // keeps the matched ones.
  std::vector<Track> matchStereo(std::vector<Track> tracks,
                                 const std::vector<std::vector<StereoSeed>>& seeds,
                                 const Pyramid& left_pyr, const Pyramid& right_pyr,
                                 const cv::Size& size) const;
  // Seeds for new features: the median depth of matched tracks in the same grid cell, then
  // config.stereo_seed_depths_m.
  std::vector<std::vector<StereoSeed>> seedsForNew(const std::vector<Track>& fresh,
                                                   const std::vector<Track>& matched,
                                                   const cv::Size& size) const;
  // RANSAC per camera; cam1 only for tracks seen by it in both frames (none when !right_usable).
  std::vector<Track> rejectOutliers(std::vector<Track> tracks,
                                    const Eigen::Matrix3d& R_C0prevToC0cur,
                                    const Eigen::Matrix3d& R_C1prevToC1cur,
                                    bool right_usable) const;
  std::vector<Track> prune(std::vector<Track> tracks, const cv::Size& size) const;
  std::vector<Track> detectNew(const cv::Mat& left, const std::vector<Track>& existing);
  // Starts the cool-down of cells whose new corners all failed stereo; counts the others down.
  void updateCooldown(const std::vector<Track>& detected, const std::vector<Track>& matched,
                      const cv::Size& size);

  StereoRigCalibration rig_;
  TrackerConfig config_;
  CameraModel cam0_, cam1_;
  StereoGeometry stereo_;
  // The rotation R_C0prevToC0cur measured from the tracks (the prior when it cannot be), and the
  // gyro bias update it implies.
  Eigen::Matrix3d measureRotation(const std::vector<Track>& tracks, const Eigen::Matrix3d& R_prior,
                                  const Eigen::Matrix3d& R_IcurToIprev_gyro, double dt_s);
  RightCameraCheck right_check_;
  std::vector<int> cell_cooldown_;  // frames left before a cell is searched again
  std::vector<ImuSample> imu_buffer_;
  Eigen::Vector3d gyro_bias_radps_ = Eigen::Vector3d::Zero();
  // Velocity of C0 in C0 from the last measured motion (p_C0previnC0cur / dt), if any.
  std::optional<Eigen::Vector3d> velocity_C0_mps_;
  Pyramid prev_left_pyr_;
  std::vector<Track> tracks_;
  bool has_prev_ = false;
  TimeNs prev_t_imu_ns_ = 0;
  std::uint64_t next_id_ = 0;
  std::uint64_t frame_index_ = 0;
  FrameStats stats_;
};

}  // namespace dsvio::frontend
