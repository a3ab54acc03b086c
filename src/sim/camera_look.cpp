#include "sim/camera_look.hpp"

#include <algorithm>
#include <cmath>

namespace dsvio::sim {
namespace {

constexpr int kSettleIterations = 8;

Pose poseAt(const Trajectory& trajectory, TimeNs t_ns) {
  return trajectory.evaluate(std::clamp(t_ns, trajectory.startNs(), trajectory.endNs())).pose;
}

}  // namespace

RealisticCamera::RealisticCamera(const CameraRenderer& renderer, double focal_px, int camera,
                                 const SensorLook& look)
    : renderer_(&renderer),
      focal_px_(focal_px),
      look_(look),
      sensor_(renderer.width(), renderer.height(), look.camera[camera == 0 ? 0 : 1], look),
      ae_(look) {}

// The automatic exposure of a camera that ran before the sequence: iterate the metering on a
// noise-free preview until the mean grey level reaches the target.
void RealisticCamera::settle(const std::vector<float>& radiance, const CaptureOptions& options) {
  double mean = 0.0;
  for (float r : radiance) mean += r;
  mean /= std::max<size_t>(radiance.size(), 1);
  ae_.settle(mean * options.scene_brightness);
  const float scale_per_product = static_cast<float>(255.0 * options.scene_brightness);
  for (int it = 0; it < kSettleIterations; ++it) {
    const float s = scale_per_product * static_cast<float>(ae_.product());
    double sum = 0.0;
    for (int y = 0; y < sensor_.height(); y += 2) {
      for (int x = 0; x < sensor_.width(); x += 2) {
        const float g =
            s * sensor_.vignetting(x, y) * radiance[static_cast<size_t>(y) * sensor_.width() + x];
        sum += std::min(255.0f, g);
      }
    }
    const double n =
        static_cast<double>(((sensor_.height() + 1) / 2) * ((sensor_.width() + 1) / 2));
    ae_.update(sum / n);
  }
  settled_ = true;
}

ImageU8 RealisticCamera::capture(const RenderScene& scene, const Trajectory& trajectory,
                                 TimeNs t_ns, const CaptureOptions& options,
                                 std::uint64_t noise_key) {
  if (!settled_) settle(renderer_->render(scene, poseAt(trajectory, t_ns)), options);
  ExposureSetting setting = ae_.setting();
  if (options.fixed_exposure_s > 0.0) {
    setting.exposure_s = options.fixed_exposure_s;
    setting.gain = std::clamp(ae_.product() * look_.reference_exposure_s / setting.exposure_s, 1.0,
                              look_.max_gain);
  }
  // Motion over the exposure decides how finely it is integrated.
  const TimeNs half_ns = static_cast<TimeNs>(std::llround(0.5e9 * setting.exposure_s));
  const Pose a = poseAt(trajectory, t_ns - half_ns), b = poseAt(trajectory, t_ns + half_ns);
  const double rotation = a.q_ItoG.angularDistance(b.q_ItoG);
  const double translation = (b.p_IinG - a.p_IinG).norm();
  SensorLook plan_look = look_;
  if (options.fixed_subframes > 0) {
    plan_look.max_subframes = options.fixed_subframes;
    plan_look.max_blur_step_px = 1e-9;  // always the maximum, i.e. the fixed count
  }
  const Subframes sub =
      planSubframes(t_ns, setting.exposure_s, rotation, translation, focal_px_, plan_look);
  radiance_.assign(static_cast<size_t>(renderer_->width()) * renderer_->height(), 0.0f);
  for (TimeNs ts : sub.t_ns) {
    renderer_->accumulate(scene, poseAt(trajectory, ts), sub.weight, &radiance_);
  }
  ExposureSetting develop_setting = setting;
  develop_setting.gain *= options.camera_gain;
  const float brightness = static_cast<float>(options.scene_brightness);
  if (brightness != 1.0f) {
    for (float& r : radiance_) r *= brightness;
  }
  ImageU8 image = sensor_.develop(&radiance_, develop_setting, noise_key, options.noise_scale);
  ae_.update(meanGrey(image) / options.camera_gain);
  last_setting_ = setting;
  last_subframes_ = static_cast<int>(sub.t_ns.size());
  return image;
}

}  // namespace dsvio::sim
