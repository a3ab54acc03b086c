// The realistic look of rendered sequences: the parameters that make rendered EuRoC-like images
// about as hard for a tracker as the real MH_01 ones (measured with `dsvio track` against the real
// clip; docs/realism.md). The clean look of earlier versions (busy texture everywhere, fixed
// exposure, no blur, additive Gaussian noise) stays available behind SimConfig::clean.
//
// What the realistic look adds, each with its own module:
// - scene (scene_look.hpp): a machine-hall sized room (far walls), many quiet low-texture areas
//   with a few busy ones, repeated patterns on some surfaces, light that varies from surface to
//   surface, bright lamps that saturate, a floor just below the take-off spot, and relief
//   (relief.hpp: slats and perforated plates over a shadowed recess, whose parallax makes
//   occlusion corners that slide with the viewpoint: the main reason real tracks end early);
// - exposure (exposure.hpp): automatic exposure and gain per camera that follow the brightness of
//   what the camera sees, and motion blur integrated over the real exposure time along the
//   trajectory;
// - sensor (sensor_model.hpp): vignetting, slight defocus, shot and read noise, 8-bit quantization
//   with clipping, and a right camera whose response differs a little from the left one's.
#pragma once

namespace dsvio::sim {

struct SceneLook {
  double room_margin_m = 7.0;      // walls this far beyond the path: a hall, not a box
  double obstacles_per_m2 = 0.05;  // of floor area (capped by max_obstacles)
  int max_obstacles = 40;
  double quiet_prob = 0.75;      // fraction of 1 m cells that carry almost no fine texture
  double quiet_contrast = 0.15;  // mean contrast of their fine texture, relative to a busy cell
  double repeated_prob = 0.25;   // surfaces with a repeated pattern at one of the finer scales
  double light_min = 0.35, light_max = 1.25;  // light factor of a surface (albedo multiplier)
  int railings = 12;           // railings and fences: posts and two rails, 2-6 m long
  int pipes = 8;               // long horizontal pipes high in the hall
  double sheen_prob = 0.1;     // surfaces with a metal sheen (view-dependent highlight)
  double sheen_max = 3.0;      // its strongest peak, × albedo
  int lamps = 10;              // bright lamps under the ceiling and on the walls
  double lamp_radiance = 6.0;  // far above white: they saturate at any usable exposure
  // Relief (relief.hpp): slats or holes over a shadowed recess, in square regions of the surfaces.
  double relief_face_prob = 1.0;    // faces that have relief regions at all
  double relief_region_m = 1.5;     // side of a region
  double relief_region_prob = 0.5;  // regions of such a face with relief
  double relief_depth_min_m = 0.02, relief_depth_max_m = 0.12;
  double relief_period_min_m = 0.03, relief_period_max_m = 0.12;
  double relief_holes_prob = 0.3;
};

// One camera's sensor response (the two cameras of the rig differ a little).
struct CameraResponse {
  double gain = 1.0;                                    // relative sensitivity
  double black_level = 0.0;                             // [grey levels] added before quantization
  double vignetting_r2 = -0.32, vignetting_r4 = -0.12;  // 1 + a r² + b r⁴, r = 1 at the corner
  double centre_dx_px = 0.0, centre_dy_px = 0.0;        // optical centre of the falloff vs image
  double defocus_sigma_px = 0.55;                       // Gaussian blur of the optics
};

struct SensorLook {
  // Radiance 1 (white surface in full light) gives 255 grey levels at this exposure and gain 1.
  double reference_exposure_s = 0.006;
  double min_exposure_s = 0.0002, max_exposure_s = 0.012;
  double max_gain = 4.0;
  double target_grey = 105.0;  // automatic exposure drives the mean grey level towards this
  // The sensor's AEC/AGC (the MT9V034 of EuRoC's VI-sensor) leaves exposure and gain alone while
  // the mean grey level is within ae_tolerance of the target, and corrects at once when it leaves
  // that band: image brightness drifts with the scene and then steps, in each camera on its own
  // (the real MH_01 clip: steps of 2-15 % from one frame to the next, ~1 in 7 frames above 2 %).
  double ae_tolerance = 0.05;  // relative band around target_grey without correction
  double ae_rate = 1.0;        // fraction of the log error corrected by a correcting frame
  // Noise: variance [grey²] = read² + shot_grey_per_electron · gain · grey (photon statistics).
  double read_noise = 1.0;                // [grey levels]
  double shot_grey_per_electron = 0.012;  // 255 grey levels ≈ 21000 e⁻ at gain 1
  // Sub-frame spacing of the exposure integral, in image motion: blur under it is left to the
  // defocus (two sub-frames cost twice a frame; the near floor of the hall often blurs 1.5-2.5 px).
  double max_blur_step_px = 2.5;
  int max_subframes = 2;
  CameraResponse camera[2] = {
      CameraResponse{},
      CameraResponse{0.93, 2.0, -0.40, -0.08, 9.0, -6.0, 0.65},
  };
};

struct RealisticLook {
  SceneLook scene;
  SensorLook sensor;
};

}  // namespace dsvio::sim
