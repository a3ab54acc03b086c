#include "sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "core/log.hpp"
#include "io/calibration_yaml.hpp"
#include "io/trajectory_io.hpp"
#include "sim/asl_writer.hpp"
#include "sim/calibration_error.hpp"
#include "sim/camera_look.hpp"
#include "sim/imu_synth.hpp"
#include "sim/imu_vibration.hpp"
#include "sim/profiles.hpp"
#include "sim/renderer.hpp"
#include "sim/replay.hpp"
#include "sim/scene_look.hpp"
#include "sim/sequence_plan.hpp"
#include "sim/texture.hpp"
#include "sim/trajectory.hpp"
#include "sim/truth_error.hpp"
#include "sim/vibration_envelope.hpp"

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

std::string formatNotes(const SimConfig& c, const SimSummary& s, const SequencePlan& plan,
                        const std::string& calibration_notes) {
  const PhotometricConfig& p = c.photometric;
  const StereoRigCalibration& rig = plan.rig;
  const char* kinds[] = {"constant", "ramp", "step"};
  char noise[64];
  std::snprintf(noise, sizeof noise, "%.9g", c.imu_noise_scale);
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "start_s: %.9g\nduration_s: %.9g\nseed: %llu\nimu_noise_scale: %s\n"
      "camera_rate_hz: %.9g\nimu_rate_hz: %.9g\nresolution: %dx%d\n"
      "photometric: gain0=%.9g gain1=%.9g brightness=%s:%.9g step_at_s=%.9g "
      "blur_exposure_s=%.9g blur_subframes=%d noise_sigma=%.9g\n"
      "frames: %zu\nimu_samples: %zu\nobstacles: %zu\nlook: %s\n",
      c.start_s, s.duration_s, static_cast<unsigned long long>(c.seed),
      c.replay_dir.empty() ? noise : "real IMU (replayed)", plan.camera_rate_hz, rig.imu_rate_hz,
      rig.cam0.width, rig.cam0.height, p.gain[0], p.gain[1], kinds[static_cast<int>(p.brightness)],
      p.brightness_factor, p.step_at_s, p.blur_exposure_s, blurSubframes(p), p.noise_sigma,
      s.frames, s.imu_samples, s.obstacles,
      c.clean ? "clean" : "realistic (auto exposure, motion blur, vignetting, defocus, noise)");
  return "generator: dsvio sim\n" + plan.notes + buf + calibration_notes;
}

// A replay's ground truth is a measurement, not the true pose (truth_error.hpp): it is written as
// the rig's path ⊕ a smooth error. Synthetic sequences' ground truth is the truth.
TruthErrorConfig replayTruthError(const SimConfig& c, const SequencePlan& plan) {
  TruthErrorConfig t;
  if (c.clean || c.replay_dir.empty()) return t;
  t.position_rms_m = 1e-3 * c.truth_error_mm;
  t.rotation_rms_rad = c.truth_error_deg * 3.14159265358979323846 / 180.0;
  t.t0_ns = plan.t0_ns;
  t.seed = hashMix(c.seed ^ 0x6A09E667F3BCC908ull);
  return t;
}

std::string truthErrorNotes(const TruthErrorConfig& t) {
  if (t.position_rms_m <= 0.0 && t.rotation_rms_rad <= 0.0) return "";
  char buf[384];
  std::snprintf(buf, sizeof buf,
                "ground_truth_error: position_rms_mm=%.9g rotation_rms_deg=%.9g band_hz=%.9g-%.9g "
                "full_from_speed_mps=%.9g full_from_rate_radps=%.9g (written ground truth = the "
                "rendered rig's path + error, in proportion below those)\n",
                1e3 * t.position_rms_m, t.rotation_rms_rad * 180.0 / 3.14159265358979323846,
                t.min_frequency_hz, t.max_frequency_hz, t.reference_speed_mps,
                t.reference_rate_radps);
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

// The realistic look's frames (camera_look.hpp): automatic exposure per camera, motion blur over
// the exposure, the sensor model; the photometric options act as documented in photometricHelp().
Status renderRealistic(const SimConfig& c, const StereoRigCalibration& true_rig,
                       const SequencePlan& plan, TimeNs shift_ns, const Trajectory& traj,
                       const RenderScene& scene, const CameraRenderer* const (&cams)[2],
                       double duration_s, AslWriter* writer, const SimProgress& progress) {
  const PhotometricConfig& photo = c.photometric;
  RealisticCamera look_cams[2] = {RealisticCamera(*cams[0], true_rig.cam0.fx, 0, c.look.sensor),
                                  RealisticCamera(*cams[1], true_rig.cam1.fx, 1, c.look.sensor)};
  CaptureOptions options;
  options.noise_scale = photo.noise_sigma / PhotometricConfig{}.noise_sigma;
  options.fixed_exposure_s = photo.blur_exposure_s;
  options.fixed_subframes = photo.blur_samples;
  for (std::size_t j = 0; j < plan.frames.size(); ++j) {
    const TimeNs t = plan.frames[j].t_ns;
    options.scene_brightness = brightnessFactor(photo, nsToSec(t - plan.t0_ns), duration_s);
    for (int cam = 0; cam < 2; ++cam) {
      if (!plan.frames[j].camera[cam]) continue;
      options.camera_gain = photo.gain[cam];
      const ImageU8 image =
          look_cams[cam].capture(scene, traj, t + shift_ns, options,
                                 hashCell(c.seed, static_cast<std::int64_t>(j), cam, 0x5E45));
      DSVIO_RETURN_IF_ERROR(writer->writeImage(cam, t, image));
    }
    if (progress) progress(j + 1, plan.frames.size());
  }
  return Status::ok();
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

namespace {

// `rig` with the cameras and camera-IMU extrinsics of `cameras` (IMU noise and rate kept).
StereoRigCalibration withCameras(const StereoRigCalibration& rig,
                                 const StereoRigCalibration& cameras) {
  StereoRigCalibration out = rig;
  out.cam0 = cameras.cam0;
  out.cam1 = cameras.cam1;
  out.T_C0toI = cameras.T_C0toI;
  out.T_C1toI = cameras.T_C1toI;
  return out;
}

}  // namespace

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

namespace {

// The synthetic sequence: the trajectory or profile fitted, frames on an exact grid, the IMU
// synthesized along it.
Expected<SequencePlan> planSynthetic(const SimConfig& c, const StereoRigCalibration& rig) {
  const std::string where =
      c.trajectory_file.empty() ? "profile " + c.profile : c.trajectory_file.string();
  if (!(c.camera_rate_hz > 0.0 && c.imu_rate_hz > 0.0 && std::isfinite(c.camera_rate_hz) &&
        std::isfinite(c.imu_rate_hz))) {
    return makeError("simulator", "camera and IMU rates must be positive");
  }
  if (!(c.imu_noise_scale >= 0.0 && std::isfinite(c.imu_noise_scale))) {
    return makeError("simulator", "the IMU noise scale must be finite and not negative");
  }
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
  imu_cfg.noise = rig.imu_noise;
  imu_cfg.noise_scale = c.imu_noise_scale;
  imu_cfg.initial_b_g_std = c.initial_gyro_bias_std * c.imu_noise_scale;
  imu_cfg.initial_b_a_std = c.initial_accel_bias_std * c.imu_noise_scale;
  imu_cfg.seed = hashMix(c.seed ^ 0x1B873593ull);
  imu_cfg.vibration = profileVibration(c);
  auto imu = synthesizeImu(traj, t0, t_end - imu_period, imu_cfg);
  if (!imu) return makeError(where, imu.message());
  ImuVibrationConfig vibration = eurocMavVibration();
  vibration.scale = c.clean ? 0.0 : c.imu_vibration_scale * c.imu_noise_scale;
  vibration.seed = hashMix(c.seed ^ 0x7EB1A7E5ull);
  if (vibration.scale > 0.0) {
    auto envelope_cfg = vibrationEnvelopeByName(c.imu_vibration_envelope);
    if (!envelope_cfg) return makeError(where, envelope_cfg.message());
    if (envelope_cfg->enabled) {
      if (!envelope_cfg->bands.empty()) vibration.bands = envelope_cfg->bands;
      // The level follows the true motion; the envelope is a real rig's at noise scale 1.
      std::vector<KinematicState> motion;
      motion.reserve(imu->imu.size());
      for (const ImuSample& s : imu->imu) motion.push_back(traj.evaluate(s.t_ns));
      auto envelope = vibrationEnvelope(*envelope_cfg, motion, c.imu_rate_hz);
      if (!envelope) return makeError(where, envelope.message());
      for (Vector6d& e : *envelope) e *= c.imu_vibration_scale * c.imu_noise_scale;
      const std::vector<Vector6d> scales = vibrationScales(
          *envelope, whiteNoiseDiffStd(c.rig.imu_noise, c.imu_noise_scale, c.imu_rate_hz),
          vibration);
      DSVIO_RETURN_IF_ERROR(addVibration(vibration, c.imu_rate_hz, &imu->imu, &scales));
    } else {
      DSVIO_RETURN_IF_ERROR(addVibration(vibration, c.imu_rate_hz, &imu->imu));
    }
  }

  SequencePlan plan;
  plan.rig = c.resolution_scale != 1.0 ? scaledRig(rig, c.resolution_scale) : rig;
  plan.camera_rate_hz = c.camera_rate_hz;
  plan.t0_ns = t0;
  plan.t_end_ns = t_end;
  for (std::int64_t j = 0; j < n_frames; ++j) plan.frames.push_back({t0 + j * cam_period});
  plan.truth = groundTruthAtImu(traj, *imu);
  plan.imu = std::move(imu->imu);
  plan.imu_rows = plan.imu.size();
  plan.truth_rows = plan.truth.size();
  plan.notes = "trajectory: " + where + "\n";
  plan.traj = std::move(*fitted);
  return plan;
}

}  // namespace

Expected<SimSummary> simulate(const SimConfig& c, const std::filesystem::path& out,
                              const SimProgress& progress) {
  if (!(c.start_s >= 0.0 && c.duration_s >= 0.0 && std::isfinite(c.start_s + c.duration_s))) {
    return makeError("simulator", "start and duration must be finite and not negative");
  }
  if (!(c.resolution_scale > 0.0 && c.resolution_scale <= 1.0)) {
    return makeError("simulator", "the resolution scale must be in (0, 1]");
  }
  if (!std::isfinite(c.timeshift_ms) || std::abs(c.timeshift_ms) > 1000.0) {
    return makeError("simulator", "the time shift must be finite and at most 1000 ms");
  }
  const StereoRigCalibration rig = c.camera_rig ? withCameras(c.rig, *c.camera_rig) : c.rig;
  DSVIO_RETURN_IF_ERROR(validate(rig, "simulator rig"));
  const TimeNs shift_ns = std::llround(c.timeshift_ms * 1e6);  // true t_imu = t_cam + shift

  Expected<SequencePlan> planned = Error{};
  if (c.replay_dir.empty()) {
    planned = planSynthetic(c, rig);
  } else {
    auto source = readReplaySource(c.replay_dir);
    if (!source) return source.error();
    if (c.camera_rig) source->rig = withCameras(source->rig, *c.camera_rig);
    if (c.resolution_scale != 1.0) source->rig = scaledRig(source->rig, c.resolution_scale);
    ReplayOptions options;
    options.start_s = c.start_s;
    options.duration_s = c.duration_s;
    options.render_shift_ns = shift_ns;
    if (c.replay_knot_spacing_s > 0.0) options.knot_spacing_s = c.replay_knot_spacing_s;
    planned = planReplay(*source, options);
  }
  if (!planned) return planned.error();
  SequencePlan& plan = *planned;
  const Trajectory& traj = *plan.traj;
  const std::string where = plan.notes.substr(0, plan.notes.find('\n'));

  // The rig the images see against the calibration written.
  CalibrationErrorConfig calib_cfg;
  calib_cfg.kalibr_errors = !c.clean;
  calib_cfg.extrinsic_error_set = c.extrinsic_error_set;
  calib_cfg.extrinsic_error_deg = c.extrinsic_error_deg;
  calib_cfg.extrinsic_error_mm = c.extrinsic_error_mm;
  calib_cfg.timeshift_ns = shift_ns;
  calib_cfg.pixel_scale = c.resolution_scale;
  calib_cfg.seed = c.seed;
  auto rigs = drawRigTruth(plan.rig, calib_cfg);
  if (!rigs) return rigs.error();
  // Images show the pose at stamp + shift: frames whose instant the trajectory lacks are dropped.
  const auto uncovered = [&](const FrameStamp& f) {
    return f.t_ns + shift_ns < traj.startNs() || f.t_ns + shift_ns > traj.endNs();
  };
  plan.frames.erase(std::remove_if(plan.frames.begin(), plan.frames.end(), uncovered),
                    plan.frames.end());
  if (plan.frames.empty()) return makeError(where, "no frame inside the trajectory");

  // Scene around the simulated stretch of the path.
  std::vector<Eigen::Vector3d> path;
  for (TimeNs t = plan.t0_ns; t <= plan.t_end_ns; t += kScenePathStepNs) {
    path.push_back(
        traj.evaluate(std::clamp(t + shift_ns, traj.startNs(), traj.endNs())).pose.p_IinG);
  }
  SceneConfig scene_cfg =
      c.clean ? c.scene : hallSceneConfig(c.scene, c.look.scene, !c.replay_dir.empty());
  scene_cfg.seed = hashMix(c.seed ^ 0xE6546B64ull);
  auto scene = buildScene(path, scene_cfg);
  if (!scene) return makeError(where, scene.message());
  const RenderScene render_scene =
      c.clean ? compileScene(*scene)
              : compileHallScene(*scene,
                                 placeHallExtras(*scene, path, scene_cfg.clearance_m, c.look.scene,
                                                 hashMix(c.seed ^ 0x27D4EB2Full)),
                                 c.look.scene);
  const StereoRigCalibration& true_rig = rigs->truth;
  auto cam0 = CameraRenderer::create(true_rig.cam0, true_rig.T_C0toI);
  if (!cam0) return cam0.error();
  auto cam1 = CameraRenderer::create(true_rig.cam1, true_rig.T_C1toI);
  if (!cam1) return cam1.error();
  const CameraRenderer* cams[2] = {&*cam0, &*cam1};

  auto writer = AslWriter::create(out, c.overwrite);
  if (!writer) return writer.error();
  SimSummary summary;
  summary.frames = plan.frames.size();
  summary.imu_samples = plan.imu_rows;
  summary.ground_truth_rows = plan.truth_rows;
  summary.t0_ns = plan.frames.front().t_ns;
  summary.duration_s = static_cast<double>(plan.t_end_ns - plan.t0_ns) / 1e9;
  summary.obstacles = scene->boxes.size();
  summary.width = true_rig.cam0.width;
  summary.height = true_rig.cam0.height;
  logger()->info("sim: {} frames, {} IMU samples, {} obstacles, output {}", summary.frames,
                 summary.imu_samples, summary.obstacles, writer->finalDir().string());

  // Clean look: each image averages its blur sub-frames, then gain, brightness and noise.
  const PhotometricConfig& photo = c.photometric;
  const int subframes = blurSubframes(photo);
  const double exposure_ns = photo.blur_exposure_s * 1e9;
  std::vector<float> radiance;
  const TruthErrorConfig truth_error_cfg = replayTruthError(c, plan);
  auto truth_csv =
      perturbTruthRows(plan.truth_csv, traj, TruthError(truth_error_cfg), c.replay_dir.string());
  if (!truth_csv) return truth_csv.error();
  if (!c.clean) {
    DSVIO_RETURN_IF_ERROR(renderRealistic(c, true_rig, plan, shift_ns, traj, render_scene, cams,
                                          summary.duration_s, &*writer, progress));
  }
  for (std::size_t j = 0; c.clean && j < plan.frames.size(); ++j) {
    const TimeNs t = plan.frames[j].t_ns;
    const TimeNs t_pose = t + shift_ns;
    const double brightness = brightnessFactor(photo, nsToSec(t - plan.t0_ns), summary.duration_s);
    for (int cam = 0; cam < 2; ++cam) {
      if (!plan.frames[j].camera[cam]) continue;
      radiance.assign(static_cast<size_t>(cams[cam]->width()) * cams[cam]->height(), 0.0f);
      for (int s = 0; s < subframes; ++s) {
        const double offset = subframes == 1 ? 0.0 : exposure_ns * ((s + 0.5) / subframes - 0.5);
        const TimeNs ts =
            std::clamp<TimeNs>(t_pose + std::llround(offset), traj.startNs(), traj.endNs());
        cams[cam]->accumulate(render_scene, traj.evaluate(ts).pose, 1.0f / subframes, &radiance);
      }
      const ImageU8 image = radianceToImage(
          radiance, cams[cam]->width(), cams[cam]->height(), photo.gain[cam] * brightness,
          photo.noise_sigma, hashCell(c.seed, static_cast<std::int64_t>(j), cam, 0x5E45));
      DSVIO_RETURN_IF_ERROR(writer->writeImage(cam, t, image));
    }
    if (progress) progress(j + 1, summary.frames);
  }
  if (!plan.imu_csv.empty()) writer->setVerbatimCsv(plan.imu_csv, std::move(*truth_csv));
  // The rig the images were really taken with, as a Kalibr camchain (true time shift included).
  DSVIO_RETURN_IF_ERROR(io::writeKalibrCamchain(
      writer->partialDir() / "simulation_true_camchain-imucam.yaml", rigs->truth));
  DSVIO_RETURN_IF_ERROR(writer->finish(
      rigs->written, plan.camera_rate_hz, plan.imu, plan.truth,
      formatNotes(c, summary, plan, rigs->notes + truthErrorNotes(truth_error_cfg))));
  return summary;
}

}  // namespace dsvio::sim
