// The realistic look (look.hpp): sensor model against its closed forms (vignetting falloff, noise
// variance), motion blur of a straight edge under constant rotation against the box-filtered step,
// automatic exposure following a brightness change with a frame of lag, hall textures quieter than
// the clean ones, and determinism per noise key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/camera_look.hpp"
#include "sim/exposure.hpp"
#include "sim/renderer.hpp"
#include "sim/scene_look.hpp"
#include "sim/sensor_model.hpp"
#include "sim/texture.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {
namespace {

CameraResponse plainResponse() {
  CameraResponse r;
  r.vignetting_r2 = 0.0;
  r.vignetting_r4 = 0.0;
  r.defocus_sigma_px = 0.0;
  return r;
}

ExposureSetting setting(double exposure_s, double gain, const SensorLook& look) {
  ExposureSetting s;
  s.reference_exposure_s = look.reference_exposure_s;
  s.exposure_s = exposure_s;
  s.gain = gain;
  return s;
}

TEST(SensorModel, VignettingFollowsItsPolynomial) {
  SensorLook look;
  CameraResponse r = plainResponse();
  r.vignetting_r2 = -0.3;
  r.vignetting_r4 = -0.1;
  r.centre_dx_px = 5.0;
  const int w = 200, h = 120;
  const SensorModel sensor(w, h, r, look);
  std::vector<float> flat(static_cast<size_t>(w) * h, 0.8f);
  const ImageU8 img =
      sensor.develop(&flat, setting(look.reference_exposure_s, 1.0, look), 1, /*noise_scale=*/0.0);
  const double cx = 0.5 * (w - 1) + 5.0, cy = 0.5 * (h - 1);
  const double r2_corner = 0.25 * (w * w + h * h);
  double worst = 0.0;
  for (int y = 0; y < h; y += 7) {
    for (int x = 0; x < w; x += 5) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2_corner;
      const double expected = 255.0 * 0.8 * (1.0 - 0.3 * r2 - 0.1 * r2 * r2);
      worst = std::max(worst, std::abs(img.at(x, y) - expected));
    }
  }
  EXPECT_LE(worst, 0.5 + 1e-3) << "only rounding may separate the image from the falloff";
  EXPECT_LT(img.at(0, 0), 0.62 * img.at(static_cast<int>(cx), static_cast<int>(cy)));
}

TEST(SensorModel, NoiseVarianceIsShotPlusRead) {
  SensorLook look;
  look.read_noise = 1.5;
  look.shot_grey_per_electron = 0.02;
  const int w = 256, h = 256;
  const SensorModel sensor(w, h, plainResponse(), look);
  for (const double gain : {1.0, 3.0}) {
    for (const float radiance : {0.1f, 0.25f}) {  // up to 191 grey levels: never clipped
      std::vector<float> flat(static_cast<size_t>(w) * h, radiance);
      const ExposureSetting s = setting(look.reference_exposure_s, gain, look);
      const ImageU8 img = sensor.develop(&flat, s, 7);
      double sum = 0.0, sum2 = 0.0;
      for (std::uint8_t p : img.pixels) {
        sum += p;
        sum2 += static_cast<double>(p) * p;
      }
      const double n = static_cast<double>(img.pixels.size());
      const double mean = sum / n, var = sum2 / n - mean * mean;
      const double signal = 255.0 * gain * radiance;
      const double model = sensor.noiseSigma(signal, gain);
      // Rounding to integers adds 1/12 grey² of variance.
      const double expected_var = model * model + 1.0 / 12.0;
      EXPECT_NEAR(mean, signal, 0.05) << "gain " << gain << " radiance " << radiance;
      EXPECT_NEAR(var, expected_var, 0.04 * expected_var)
          << "gain " << gain << " radiance " << radiance;
      EXPECT_NEAR(model * model, 1.5 * 1.5 + 0.02 * gain * signal, 1e-9);
    }
  }
}

TEST(SensorModel, SameKeySameBytesOtherKeyOtherNoise) {
  SensorLook look;
  const SensorModel sensor(64, 48, CameraResponse{}, look);
  std::vector<float> a(64 * 48, 0.3f), b = a, c = a;
  const ExposureSetting s = setting(0.005, 2.0, look);
  const ImageU8 ia = sensor.develop(&a, s, 11), ib = sensor.develop(&b, s, 11);
  const ImageU8 ic = sensor.develop(&c, s, 12);
  EXPECT_EQ(ia.pixels, ib.pixels);
  EXPECT_NE(ia.pixels, ic.pixels);
}

TEST(AutoExposure, ReachesTheTargetAndLagsAFrame) {
  SensorLook look;
  AutoExposure ae(look);
  ae.settle(0.25);
  const double grey0 = 255.0 * 0.25 * ae.product();
  EXPECT_NEAR(grey0, look.target_grey, 1e-9);
  // The scene gets 3x darker: the first frame is dark, the following ones recover.
  const double dark = 0.25 / 3.0;
  const double first = 255.0 * dark * ae.product();
  EXPECT_NEAR(first, look.target_grey / 3.0, 1e-9);
  double grey = first;
  for (int k = 0; k < 12; ++k) {
    ae.update(grey);
    grey = 255.0 * dark * ae.product();
  }
  EXPECT_NEAR(grey, look.target_grey, look.ae_tolerance * look.target_grey);
  // Exposure first, then gain.
  const ExposureSetting s = ae.setting();
  EXPECT_NEAR(s.product(), ae.product(), 1e-12);
  if (s.gain > 1.0) {
    EXPECT_DOUBLE_EQ(s.exposure_s, look.max_exposure_s);
  }
  AutoExposure bright(look);
  bright.settle(50.0);
  EXPECT_DOUBLE_EQ(bright.setting().exposure_s, look.min_exposure_s);
  EXPECT_DOUBLE_EQ(bright.setting().gain, 1.0);
}

TEST(AutoExposure, HoldsWithinItsBandAndStepsOutsideIt) {
  SensorLook look;
  AutoExposure ae(look);
  ae.settle(0.25);
  const double p0 = ae.product();
  // The scene drifts darker, by less than the band: nothing changes.
  const double inside = look.target_grey / (1.0 + 0.8 * look.ae_tolerance);
  ae.update(inside);
  EXPECT_EQ(ae.product(), p0);
  // Outside the band: one frame takes ae_rate of the log error at once (a brightness step).
  const double outside = look.target_grey / (1.0 + 2.0 * look.ae_tolerance);
  ae.update(outside);
  EXPECT_NEAR(std::log(ae.product() / p0), look.ae_rate * std::log(look.target_grey / outside),
              1e-12);
  EXPECT_GT(ae.product(), p0 * (1.0 + look.ae_tolerance));
}

TEST(Exposure, SubframesFollowTheImageMotion) {
  SensorLook look;
  look.max_blur_step_px = 0.5;
  look.max_subframes = 8;
  const TimeNs t = 1'000'000'000;
  EXPECT_EQ(planSubframes(t, 0.004, 0.0, 0.0, 460.0, look).t_ns.size(), 1u);
  const Subframes s = planSubframes(t, 0.004, 0.003, 0.0, 460.0, look);  // 1.38 px
  ASSERT_EQ(s.t_ns.size(), 3u);
  EXPECT_FLOAT_EQ(s.weight, 1.0f / 3.0f);
  EXPECT_EQ(s.t_ns[1], t);  // centred on the stamp
  EXPECT_EQ(s.t_ns[2] - s.t_ns[0], 2 * 4'000'000 / 3);
  EXPECT_EQ(planSubframes(t, 0.01, 0.5, 0.0, 460.0, look).t_ns.size(), 8u);
}

// A camera (body = camera) at the origin looking along G z, turning about its y axis (image
// motion along x) at `rate` rad/s, before a bright disc whose left edge is the line x = 0 near the
// optical axis.
struct EdgeWorld {
  RenderScene scene;
  CameraIntrinsics K;
  Trajectory trajectory;
};

Trajectory turning(double rate) {
  std::vector<StampedPose> poses;
  for (int i = 0; i <= 200; ++i) {
    StampedPose p;
    p.t_ns = static_cast<TimeNs>(i) * 5'000'000;
    const double t = 0.005 * i;
    p.pose.q_ItoG =
        Eigen::Quaterniond(Eigen::AngleAxisd(rate * (t - 0.5), Eigen::Vector3d::UnitY()));
    p.pose.p_IinG = Eigen::Vector3d::Zero();
    poses.push_back(p);
  }
  return *Trajectory::fit(poses, 0.1);
}

TEST(MotionBlur, EdgeProfileIsTheBoxFilteredStep) {
  Scene world;
  world.room.min_inG = Eigen::Vector3d(-6, -6, -6);
  world.room.max_inG = Eigen::Vector3d(6, 6, 6);
  world.textured = false;
  world.flat_albedo = 0.1f;
  const double radius = 60.0, depth = 3.0;
  DiscMarker disc;
  disc.centre_inG = Eigen::Vector3d(radius, 0.0, depth);
  disc.normal_inG = Eigen::Vector3d::UnitZ();
  disc.radius_m = radius;
  disc.albedo = 0.9f;
  world.markers.push_back(disc);
  const RenderScene scene = compileScene(world);
  CameraIntrinsics K;
  K.width = 160;
  K.height = 40;
  K.fx = K.fy = 300.0;
  K.cx = 79.5;
  K.cy = 19.5;
  auto renderer = CameraRenderer::create(K, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(renderer.isOk());

  SensorLook look;
  look.camera[0] = plainResponse();
  // A dim scene for the fixed 5-10 ms exposures (gain 1): the bright side stays below 255.
  look.reference_exposure_s = 0.025;
  look.max_blur_step_px = 0.25;
  look.max_subframes = 32;
  const double rate = 1.5, exposure = 0.01;  // 4.5 px of smear
  const Trajectory traj = turning(rate);
  const TimeNs t_mid = 500'000'000;  // zero rotation: the edge at the principal point
  CaptureOptions options;
  options.noise_scale = 0.0;
  options.fixed_exposure_s = exposure;
  RealisticCamera cam(*renderer, K.fx, 0, look);
  const ImageU8 img = cam.capture(scene, traj, t_mid, options, 1);
  ASSERT_GE(cam.lastSubframes(), 16);

  // Mean profile over the central rows, normalized between the two plateaus.
  std::vector<double> profile(K.width, 0.0);
  for (int y = 15; y < 25; ++y) {
    for (int x = 0; x < K.width; ++x) profile[x] += img.at(x, y) / 10.0;
  }
  const double lo = profile[10], hi = profile[K.width - 11];
  ASSERT_GT(hi - lo, 60.0);
  // dP/dx as a distribution over x: mean = the edge at mid-exposure, spread = box(w) * box(1 px).
  double m0 = 0.0, m1 = 0.0, m2 = 0.0;
  for (int x = 0; x + 1 < K.width; ++x) {
    const double d = (profile[x + 1] - profile[x]) / (hi - lo);
    const double at = x + 0.5;
    m0 += d;
    m1 += d * at;
    m2 += d * at * at;
  }
  const double mean = m1 / m0, spread = std::sqrt(m2 / m0 - mean * mean);
  const double smear_px = K.fx * rate * exposure;
  const double expected = std::sqrt(smear_px * smear_px / 12.0 + 1.0 / 12.0);
  EXPECT_NEAR(m0, 1.0, 0.02);
  EXPECT_NEAR(mean, K.cx, 0.15) << "blur is centred on the stamp";
  EXPECT_NEAR(spread, expected, 0.1 * expected) << "smear " << smear_px << " px";
  // Half the exposure, half the smear.
  options.fixed_exposure_s = 0.5 * exposure;
  RealisticCamera cam2(*renderer, K.fx, 0, look);
  const ImageU8 img2 = cam2.capture(scene, traj, t_mid, options, 1);
  const double lo2 = img2.at(10, 20), hi2 = img2.at(K.width - 11, 20);
  int widest_ramp = 0, narrow_ramp = 0;
  for (int x = 0; x < K.width; ++x) {
    const double a = (img.at(x, 20) - lo) / (hi - lo), b = (img2.at(x, 20) - lo2) / (hi2 - lo2);
    widest_ramp += a > 0.1 && a < 0.9;
    narrow_ramp += b > 0.1 && b < 0.9;
  }
  EXPECT_LT(narrow_ramp, widest_ramp);
}

TEST(RealisticCamera, SameInputsSameBytes) {
  Scene world;
  world.room.min_inG = Eigen::Vector3d(-4, -4, -4);
  world.room.max_inG = Eigen::Vector3d(4, 4, 4);
  world.texture_seed = 5;
  const RenderScene scene = compileHallScene(world, HallExtras{}, SceneLook{});
  CameraIntrinsics K;
  K.width = 96;
  K.height = 64;
  K.fx = K.fy = 80.0;
  K.cx = 47.5;
  K.cy = 31.5;
  auto renderer = CameraRenderer::create(K, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(renderer.isOk());
  const Trajectory traj = turning(2.0);
  const SensorLook look;
  std::vector<std::vector<std::uint8_t>> runs;
  for (int run = 0; run < 2; ++run) {
    RealisticCamera cam(*renderer, K.fx, 1, look);
    std::vector<std::uint8_t> bytes;
    for (int j = 0; j < 4; ++j) {
      const ImageU8 img = cam.capture(scene, traj, 300'000'000 + j * 50'000'000, CaptureOptions{},
                                      static_cast<std::uint64_t>(j));
      bytes.insert(bytes.end(), img.pixels.begin(), img.pixels.end());
    }
    runs.push_back(bytes);
  }
  EXPECT_EQ(runs[0], runs[1]);
}

// Fraction of 3 cm windows on a 6 m square whose albedo range exceeds 0.1: how much of a surface
// is busy enough for a corner detector.
double busyFraction(const SurfaceTexture& tex) {
  int busy = 0, total = 0;
  for (int i = 0; i < 120; ++i) {
    for (int j = 0; j < 120; ++j) {
      const float u0 = -3.0f + 0.05f * i, v0 = -3.0f + 0.05f * j;
      float lo = 1.0f, hi = 0.0f;
      for (int k = 0; k < 4; ++k) {
        const float a = textureAlbedo(tex, u0 + 0.01f * k, v0 + 0.01f * (k % 2), 0.003f);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
      busy += (hi - lo) > 0.1f;
      ++total;
    }
  }
  return static_cast<double>(busy) / total;
}

TEST(HallTexture, MostlyQuietWithBusyCells) {
  const SceneLook look;
  double clean = 0.0, hall = 0.0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    clean += busyFraction(makeSurfaceTexture(seed)) / 4.0;
    hall += busyFraction(makeHallTexture(seed, look)) / 4.0;
  }
  EXPECT_GT(hall, 0.05) << "some busy cells remain";
  EXPECT_LT(hall, 0.6 * clean) << "clean " << clean << ", hall " << hall;
  // The clean defaults are the identity: same texture as before the look parameters existed.
  SurfaceTexture t = makeSurfaceTexture(3);
  t.quiet_prob = 0.0f;
  EXPECT_EQ(textureAlbedo(t, 0.31f, -1.7f, 0.002f),
            textureAlbedo(makeSurfaceTexture(3), 0.31f, -1.7f, 0.002f));
}

}  // namespace
}  // namespace dsvio::sim
