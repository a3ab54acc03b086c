// Rendering speed of the simulator: one 752×480 EuRoC stereo pair (both cameras, radiance plus
// noise/quantization), with the AVX2 path and the portable 4-lane path, the same with the
// realistic look (motion blur sub-frames, sensor model), and PNG encoding of one image as written
// by the ASL writer. Figures go in docs/.
//
//   ninja -C build sim_render_bench && ./build/bench/sim_render_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "sim/camera_look.hpp"
#include "sim/photometric.hpp"
#include "sim/renderer.hpp"
#include "sim/scene_look.hpp"
#include "sim/simulate.hpp"
#include "sim/trajectory.hpp"

namespace {

using namespace dsvio;
using namespace dsvio::sim;

// A room around an 8 m × 5 m loop (like the mav profile) and poses along it, looking ahead.
struct BenchScene {
  RenderScene scene;
  std::vector<Pose> poses;
};

std::vector<Eigen::Vector3d> benchPath() {
  std::vector<Eigen::Vector3d> path;
  for (int i = 0; i < 400; ++i) {
    const double a = 2.0 * M_PI * i / 400.0;
    path.emplace_back(4.0 * std::cos(a), 2.5 * std::sin(a), 1.2 + 0.3 * std::sin(3 * a));
  }
  return path;
}

const BenchScene& benchScene() {
  static const BenchScene s = [] {
    BenchScene b;
    const std::vector<Eigen::Vector3d> path = benchPath();
    SceneConfig cfg;
    cfg.seed = 1;
    b.scene = compileScene(*buildScene(path, cfg));
    for (size_t i = 0; i < path.size(); i += 20) {
      const Eigen::Vector3d fwd = (path[(i + 1) % path.size()] - path[i]).normalized();
      Eigen::Matrix3d R_ItoG;
      R_ItoG.col(0) = Eigen::Vector3d::UnitZ();  // EuRoC mounting: I x up, z forward
      R_ItoG.col(2) = (fwd - fwd.z() * Eigen::Vector3d::UnitZ()).normalized();
      R_ItoG.col(1) = R_ItoG.col(2).cross(R_ItoG.col(0));
      Pose p;
      p.q_ItoG = Eigen::Quaterniond(R_ItoG);
      p.p_IinG = path[i];
      b.poses.push_back(p);
    }
    return b;
  }();
  return s;
}

void renderStereo(benchmark::State& state, bool allow_avx2) {
  const BenchScene& b = benchScene();
  const StereoRigCalibration rig = eurocDefaultRig();
  auto cam0 = CameraRenderer::create(rig.cam0, rig.T_C0toI);
  auto cam1 = CameraRenderer::create(rig.cam1, rig.T_C1toI);
  cam0->setAllowAvx2(allow_avx2);
  cam1->setAllowAvx2(allow_avx2);
  std::vector<float> radiance;
  size_t k = 0;
  for (auto _ : state) {
    const Pose& pose = b.poses[k++ % b.poses.size()];
    for (const CameraRenderer* cam : {&*cam0, &*cam1}) {
      radiance.assign(static_cast<size_t>(cam->width()) * cam->height(), 0.0f);
      cam->accumulate(b.scene, pose, 1.0f, &radiance);
      const ImageU8 img = radianceToImage(radiance, cam->width(), cam->height(), 1.0, 2.0, k);
      benchmark::DoNotOptimize(img.pixels.data());
    }
  }
  state.counters["stereo_frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderStereo752x480(benchmark::State& state) { renderStereo(state, true); }
void BM_RenderStereo752x480Portable(benchmark::State& state) { renderStereo(state, false); }

void BM_PngEncode752x480(benchmark::State& state) {
  const BenchScene& b = benchScene();
  const StereoRigCalibration rig = eurocDefaultRig();
  auto cam0 = CameraRenderer::create(rig.cam0, rig.T_C0toI);
  const ImageU8 img = radianceToImage(cam0->render(b.scene, b.poses[0]), cam0->width(),
                                      cam0->height(), 1.0, 2.0, 1);
  const cv::Mat mat(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
  std::vector<uchar> bytes;
  for (auto _ : state) {
    cv::imencode(".png", mat, bytes);
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
}

// The realistic look (look.hpp): hall textures and lamps, automatic exposure, motion blur
// sub-frames along the loop flown at 1 m/s, the sensor model. The scene is the clean bench scene
// with hall textures (the room size of a real run depends on the path).
void BM_RealisticStereo752x480(benchmark::State& state) {
  const BenchScene& b = benchScene();
  auto world = buildScene(benchPath(), SceneConfig{});
  if (!world) {
    state.SkipWithError(world.message().c_str());
    return;
  }
  const RenderScene scene = compileHallScene(*world, HallExtras{}, SceneLook{});
  std::vector<StampedPose> poses;
  for (size_t i = 0; i < b.poses.size(); ++i) {
    StampedPose p;
    p.t_ns = static_cast<TimeNs>(i) * 1'000'000'000;  // 20 path samples per second at ~1 m/s
    p.pose = b.poses[i];
    poses.push_back(p);
  }
  auto fitted = Trajectory::fit(poses, 2.0);
  if (!fitted) {
    state.SkipWithError(fitted.message().c_str());
    return;
  }
  const Trajectory& traj = *fitted;
  const StereoRigCalibration rig = eurocDefaultRig();
  auto cam0 = CameraRenderer::create(rig.cam0, rig.T_C0toI);
  auto cam1 = CameraRenderer::create(rig.cam1, rig.T_C1toI);
  const SensorLook look;
  RealisticCamera look0(*cam0, rig.cam0.fx, 0, look), look1(*cam1, rig.cam1.fx, 1, look);
  TimeNs t = traj.startNs();
  double subframes = 0.0;
  for (auto _ : state) {
    for (RealisticCamera* cam : {&look0, &look1}) {
      const ImageU8 img =
          cam->capture(scene, traj, t, CaptureOptions{}, static_cast<std::uint64_t>(t));
      subframes += cam->lastSubframes();
      benchmark::DoNotOptimize(img.pixels.data());
    }
    t += 50'000'000;
    if (t > traj.endNs()) t = traj.startNs();
  }
  state.counters["stereo_frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["subframes_per_image"] =
      subframes / std::max<double>(1.0, 2.0 * static_cast<double>(state.iterations()));
}

}  // namespace

BENCHMARK(BM_RenderStereo752x480)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_RealisticStereo752x480)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_RenderStereo752x480Portable)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PngEncode752x480)->Unit(benchmark::kMillisecond);
