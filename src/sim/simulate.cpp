#include "sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/log.hpp"
#include "io/trajectory_io.hpp"
#include "sim/asl_writer.hpp"
#include "sim/imu_synth.hpp"
#include "sim/profiles.hpp"
#include "sim/renderer.hpp"
#include "sim/texture.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {
namespace {

constexpr double kKnotSpacingS = 0.1;
constexpr TimeNs kScenePathStepNs = 10'000'000;  // path samples for obstacle clearance
constexpr double kProfileMarginS = 1.0;          // generated beyond the needed span

Eigen::Isometry3d isometry(const double (&m)[12]) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = m[4 * r + c];
  }
  return Eigen::Isometry3d(T);
}

CameraIntrinsics eurocCamera(double fx, double fy, double cx, double cy,
                             const std::array<double, 4>& radtan) {
  CameraIntrinsics K;
  K.width = 752;
  K.height = 480;
  K.fx = fx;
  K.fy = fy;
  K.cx = cx;
  K.cy = cy;
  K.distortion = DistortionModel::kRadtan;
  K.coeffs = radtan;
  return K;
}

std::string formatNotes(const SimConfig& c, const SimSummary& s, const StereoRigCalibration& rig) {
  const PhotometricConfig& p = c.photometric;
  const char* kinds[] = {"constant", "ramp", "step"};
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "generator: dsvio sim\n"
                "trajectory: %s\n"
                "start_s: %.9g\nduration_s: %.9g\nseed: %llu\nimu_noise_scale: %.9g\n"
                "camera_rate_hz: %.9g\nimu_rate_hz: %.9g\nresolution: %dx%d\n"
                "photometric: gain0=%.9g gain1=%.9g brightness=%s:%.9g step_at_s=%.9g "
                "blur_exposure_s=%.9g blur_subframes=%d noise_sigma=%.9g\n"
                "frames: %zu\nimu_samples: %zu\nobstacles: %zu\n",
                c.trajectory_file.empty() ? ("profile " + c.profile).c_str()
                                          : c.trajectory_file.string().c_str(),
                c.start_s, s.duration_s, static_cast<unsigned long long>(c.seed), c.imu_noise_scale,
                c.camera_rate_hz, c.imu_rate_hz, rig.cam0.width, rig.cam0.height, p.gain[0],
                p.gain[1], kinds[static_cast<int>(p.brightness)], p.brightness_factor, p.step_at_s,
                p.blur_exposure_s, blurSubframes(p), p.noise_sigma, s.frames, s.imu_samples,
                s.obstacles);
  return buf;
}

// The airframe vibration of a built-in profile's platform, scaled like the other IMU noise.
ImuVibration profileVibration(const SimConfig& c) {
  ImuVibration v;
  if (!c.trajectory_file.empty()) return v;
  for (const ProfileInfo& info : profileInfos()) {
    if (info.name != c.profile) continue;
    v.accel_rms_mps2 = info.imu_vibration_accel_mps2 * c.imu_noise_scale;
    v.gyro_rms_radps = info.imu_vibration_gyro_radps * c.imu_noise_scale;
  }
  return v;
}

// Poses to fit: the file's, or the profile's (long enough for start + duration), with profile
// times moved to an EuRoC-like epoch.
Expected<std::vector<StampedPose>> loadPoses(const SimConfig& c) {
  if (!c.trajectory_file.empty()) return io::readTrajectory(c.trajectory_file);
  const double duration = c.duration_s > 0.0 ? c.duration_s : kDefaultProfileDurationS;
  auto poses = makeProfile(c.profile, c.start_s + duration + kProfileMarginS, c.seed);
  if (!poses) return poses.error();
  for (StampedPose& p : *poses) p.t_ns += kProfileEpochNs;
  return poses;
}

}  // namespace

StereoRigCalibration eurocDefaultRig() {
  StereoRigCalibration rig;
  rig.cam0 = eurocCamera(458.654, 457.296, 367.215, 248.375,
                         {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05});
  rig.cam1 = eurocCamera(457.587, 456.134, 379.999, 255.238,
                         {-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05});
  rig.T_C0toI = isometry({0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
                          0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
                          -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949});
  rig.T_C1toI = isometry({0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556,
                          0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024,
                          -0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038});
  rig.timeshift_cam_imu_ns = 0;
  rig.imu_noise = ImuNoise{};  // core/types.hpp defaults are the ADIS16448 datasheet values
  rig.imu_rate_hz = 200.0;
  return rig;
}

StereoRigCalibration scaledRig(const StereoRigCalibration& rig, double scale) {
  StereoRigCalibration out = rig;
  for (CameraIntrinsics* K : {&out.cam0, &out.cam1}) {
    K->width = static_cast<int>(std::lround(K->width * scale));
    K->height = static_cast<int>(std::lround(K->height * scale));
    K->fx *= scale;
    K->fy *= scale;
    K->cx = (K->cx + 0.5) * scale - 0.5;  // pixel centres at integer coordinates
    K->cy = (K->cy + 0.5) * scale - 0.5;
  }
  return out;
}

Expected<SimSummary> simulate(const SimConfig& c, const std::filesystem::path& out,
                              const SimProgress& progress) {
  const std::string where =
      c.trajectory_file.empty() ? "profile " + c.profile : c.trajectory_file.string();
  if (!(c.camera_rate_hz > 0.0 && c.imu_rate_hz > 0.0 && std::isfinite(c.camera_rate_hz) &&
        std::isfinite(c.imu_rate_hz))) {
    return makeError("simulator", "camera and IMU rates must be positive");
  }
  if (!(c.start_s >= 0.0 && c.duration_s >= 0.0 && std::isfinite(c.start_s + c.duration_s))) {
    return makeError("simulator", "start and duration must be finite and not negative");
  }
  if (!(c.imu_noise_scale >= 0.0 && std::isfinite(c.imu_noise_scale))) {
    return makeError("simulator", "the IMU noise scale must be finite and not negative");
  }
  DSVIO_RETURN_IF_ERROR(validate(c.rig, "simulator rig"));
  const TimeNs imu_period = std::llround(1e9 / c.imu_rate_hz);
  const TimeNs cam_period = std::llround(1e9 / c.camera_rate_hz);
  if (cam_period % imu_period != 0) {
    return makeError("simulator", "the camera period must be a whole number of IMU periods");
  }

  // Ground truth motion.
  auto poses = loadPoses(c);
  if (!poses) return poses.error();
  auto fitted = Trajectory::fit(*poses, kKnotSpacingS);
  if (!fitted) return makeError(where, fitted.message());
  const Trajectory& traj = *fitted;

  // Time line: t0 on the IMU grid, frames on [t0, t0 + duration).
  const TimeNs first = traj.startNs() + secToNs(c.start_s);
  const TimeNs t0 = (first + imu_period - 1) / imu_period * imu_period;
  const double available_s = nsToSec(traj.endNs() - t0);
  if (t0 >= traj.endNs()) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "start %.3f s is outside the trajectory (%.3f s long)",
                  c.start_s, nsToSec(traj.endNs() - traj.startNs()));
    return makeError(where, msg);
  }
  std::int64_t n_frames = 0;
  if (c.duration_s > 0.0 || c.trajectory_file.empty()) {
    const double duration = c.duration_s > 0.0 ? c.duration_s : kDefaultProfileDurationS;
    n_frames = static_cast<std::int64_t>(std::floor(duration * c.camera_rate_hz + 1e-6));
  } else {
    n_frames = (traj.endNs() - t0 + imu_period) / cam_period;
  }
  if (n_frames < 1) {
    return makeError(where, "nothing to simulate: fewer than one frame period after the start");
  }
  const TimeNs t_end = t0 + n_frames * cam_period;  // exclusive
  if (t_end - imu_period > traj.endNs()) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "start %.3f s + duration %.3f s is outside the trajectory (%.3f s long; "
                  "%.3f s available after the start)",
                  c.start_s, nsToSec(t_end - t0), nsToSec(traj.endNs() - traj.startNs()),
                  std::max(0.0, available_s));
    return makeError(where, msg);
  }

  // IMU and its ground truth.
  ImuSynthConfig imu_cfg;
  imu_cfg.rate_hz = c.imu_rate_hz;
  imu_cfg.noise = c.rig.imu_noise;
  imu_cfg.noise_scale = c.imu_noise_scale;
  imu_cfg.initial_b_g_std = c.initial_gyro_bias_std * c.imu_noise_scale;
  imu_cfg.initial_b_a_std = c.initial_accel_bias_std * c.imu_noise_scale;
  imu_cfg.seed = hashMix(c.seed ^ 0x1B873593ull);
  imu_cfg.vibration = profileVibration(c);
  auto imu = synthesizeImu(traj, t0, t_end - imu_period, imu_cfg);
  if (!imu) return makeError(where, imu.message());
  const std::vector<GroundTruthState> truth = groundTruthAtImu(traj, *imu);

  // Scene around the simulated stretch of the path.
  std::vector<Eigen::Vector3d> path;
  for (TimeNs t = t0; t <= t_end; t += kScenePathStepNs) {
    path.push_back(traj.evaluate(std::min(t, traj.endNs())).pose.p_IinG);
  }
  SceneConfig scene_cfg = c.scene;
  scene_cfg.seed = hashMix(c.seed ^ 0xE6546B64ull);
  auto scene = buildScene(path, scene_cfg);
  if (!scene) return makeError(where, scene.message());
  const RenderScene render_scene = compileScene(*scene);
  auto cam0 = CameraRenderer::create(c.rig.cam0, c.rig.T_C0toI);
  if (!cam0) return cam0.error();
  auto cam1 = CameraRenderer::create(c.rig.cam1, c.rig.T_C1toI);
  if (!cam1) return cam1.error();
  const CameraRenderer* cams[2] = {&*cam0, &*cam1};

  auto writer = AslWriter::create(out, c.overwrite);
  if (!writer) return writer.error();
  SimSummary summary;
  summary.frames = static_cast<std::size_t>(n_frames);
  summary.imu_samples = imu->imu.size();
  summary.ground_truth_rows = truth.size();
  summary.t0_ns = t0;
  summary.duration_s = static_cast<double>(t_end - t0) / 1e9;  // exact for whole ms
  summary.obstacles = scene->boxes.size();
  logger()->info("sim: {} frames, {} IMU samples, {} obstacles, output {}", summary.frames,
                 summary.imu_samples, summary.obstacles, writer->finalDir().string());

  // Render: each image averages its blur sub-frames, then gain, brightness and noise.
  const PhotometricConfig& photo = c.photometric;
  const int subframes = blurSubframes(photo);
  const double exposure_ns = photo.blur_exposure_s * 1e9;
  std::vector<float> radiance;
  for (std::int64_t j = 0; j < n_frames; ++j) {
    const TimeNs t = t0 + j * cam_period;
    const double brightness = brightnessFactor(photo, nsToSec(t - t0), summary.duration_s);
    for (int cam = 0; cam < 2; ++cam) {
      radiance.assign(static_cast<size_t>(cams[cam]->width()) * cams[cam]->height(), 0.0f);
      for (int s = 0; s < subframes; ++s) {
        const double offset = subframes == 1 ? 0.0 : exposure_ns * ((s + 0.5) / subframes - 0.5);
        const TimeNs ts =
            std::clamp<TimeNs>(t + std::llround(offset), traj.startNs(), traj.endNs());
        cams[cam]->accumulate(render_scene, traj.evaluate(ts).pose, 1.0f / subframes, &radiance);
      }
      const ImageU8 image = radianceToImage(radiance, cams[cam]->width(), cams[cam]->height(),
                                            photo.gain[cam] * brightness, photo.noise_sigma,
                                            hashCell(c.seed, j, cam, 0x5E45));
      DSVIO_RETURN_IF_ERROR(writer->writeImage(cam, t, image));
    }
    if (progress) progress(static_cast<size_t>(j + 1), summary.frames);
  }
  DSVIO_RETURN_IF_ERROR(
      writer->finish(c.rig, c.camera_rate_hz, imu->imu, truth, formatNotes(c, summary, c.rig)));
  return summary;
}

}  // namespace dsvio::sim
