// One camera of the realistic look (look.hpp) taking pictures along a trajectory: automatic
// exposure (exposure.hpp), the scene rendered at sub-frames over the exposure and averaged (motion
// blur), then the sensor model (sensor_model.hpp). Frames must be taken in time order: the
// automatic exposure of a frame is set from the frame before, as in a real camera.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/exposure.hpp"
#include "sim/renderer.hpp"
#include "sim/sensor_model.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {

struct CaptureOptions {
  double scene_brightness = 1.0;  // global light factor (the automatic exposure compensates it)
  double camera_gain = 1.0;       // extra sensor gain the automatic exposure does not see
  double noise_scale = 1.0;       // × the sensor's noise standard deviations
  double fixed_exposure_s = 0.0;  // > 0: this exposure time, the automatic control sets the gain
  int fixed_subframes = 0;        // > 0: this many sub-frames whatever the motion
};

class RealisticCamera {
 public:
  // `camera` is 0 (left) or 1 (right): which response of look.camera it has; focal_px scales the
  // image motion that decides the number of sub-frames.
  RealisticCamera(const CameraRenderer& renderer, double focal_px, int camera,
                  const SensorLook& look);

  // The image with the exposure centred at t_ns (clamped to the trajectory's span).
  ImageU8 capture(const RenderScene& scene, const Trajectory& trajectory, TimeNs t_ns,
                  const CaptureOptions& options, std::uint64_t noise_key);

  // Of the last capture.
  const ExposureSetting& lastSetting() const { return last_setting_; }
  int lastSubframes() const { return last_subframes_; }

 private:
  void settle(const std::vector<float>& radiance, const CaptureOptions& options);
  const CameraRenderer* renderer_;
  double focal_px_;
  SensorLook look_;
  SensorModel sensor_;
  AutoExposure ae_;
  bool settled_ = false;
  ExposureSetting last_setting_;
  int last_subframes_ = 0;
  std::vector<float> radiance_;
};

}  // namespace dsvio::sim
