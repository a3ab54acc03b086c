// End-to-end tests of `dsvio eval`: files in, table/JSON/SVG out, one-line errors with exit 1.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "apps/run_cli.hpp"
#include "common/test_data.hpp"

namespace dsvio::test {
namespace {

namespace fs = std::filesystem;

constexpr long long kT0_ns = 1403636580000000000LL;

struct P {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};
using Fn = std::function<P(double)>;

// Constant velocity and constant-rate rotation about a fixed axis: ground-truth interpolation is
// exact on it, so every error below comes from the transforms the tests apply.
P linearMotion(double t) {
  return {
      Eigen::Vector3d(0.8 * t, 0.3 * t + 0.05 * std::sin(t), 1.0 + 0.2 * std::cos(t)),
      Eigen::Quaterniond(Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d(0.2, 0.1, 1).normalized()))};
}

// TUM lines (seconds, tx ty tz qx qy qz qw) of fn at t0 + offset + k·dt, after p -> s R p + t
// (orientations rotated by R).
void writeTum(const fs::path& path, const Fn& fn, int n, long long dt_ns, long long offset_ns,
              const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity(),
              const Eigen::Vector3d& t = Eigen::Vector3d::Zero(), double s = 1.0) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "# timestamp tx ty tz qx qy qz qw\n");
  for (int k = 0; k < n; ++k) {
    const long long rel = k * dt_ns + offset_ns, abs_ns = kT0_ns + rel;
    const P x = fn(static_cast<double>(rel) * 1e-9);
    const Eigen::Vector3d p = s * R * x.p + t;
    const Eigen::Quaterniond q(R * x.q.toRotationMatrix());
    std::fprintf(f, "%lld.%09lld %.12f %.12f %.12f %.15f %.15f %.15f %.15f\n", abs_ns / 1000000000,
                 abs_ns % 1000000000, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  }
  std::fclose(f);
}

// EuRoC ground truth, 8 columns (ns, p xyz, q wxyz).
void writeEurocCsv(const fs::path& path, const Fn& fn, int n, long long dt_ns) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f,
               "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], "
               "q_RS_x [], q_RS_y [], q_RS_z []\n");
  for (int k = 0; k < n; ++k) {
    const P s = fn(static_cast<double>(k * dt_ns) * 1e-9);
    std::fprintf(f, "%lld,%.12f,%.12f,%.12f,%.15f,%.15f,%.15f,%.15f\n", kT0_ns + k * dt_ns, s.p.x(),
                 s.p.y(), s.p.z(), s.q.w(), s.q.x(), s.q.y(), s.q.z());
  }
  std::fclose(f);
}

nlohmann::json readJson(const fs::path& path) { return nlohmann::json::parse(slurp(path)); }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(EvalCli, TrajectoryAgainstItselfIsZero) {
  const fs::path dir = scratchDir("eval_cli_self");
  writeTum(dir / "traj.txt", linearMotion, 400, 50'000'000, 0);
  const auto r =
      runDsvio("eval --groundtruth " + q(dir / "traj.txt") + " --estimate " + q(dir / "traj.txt") +
                   " --json " + q(dir / "e.json") + " --plot " + q(dir / "e.svg"),
               "eval_self");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ATE [m]    rmse 0.0000"), std::string::npos) << r.out;
  const auto j = readJson(dir / "e.json");
  EXPECT_EQ(j["align"], "se3");
  EXPECT_EQ(j["matched"], 400);
  EXPECT_EQ(j["estimate_poses"], 400);
  EXPECT_EQ(j["groundtruth_poses"], 400);
  EXPECT_LT(j["ate_rmse_m"].get<double>(), 1e-9);
  EXPECT_LT(j["ate_max_m"].get<double>(), 1e-9);
  EXPECT_LT(j["rot_rmse_deg"].get<double>(), 1e-6);
  ASSERT_FALSE(j["rpe"].empty());
  for (const auto& s : j["rpe"]) {
    EXPECT_GT(s["count"].get<int>(), 0);
    EXPECT_LT(s["trans_rmse_m"].get<double>(), 1e-9);
  }
  const std::string svg = slurp(dir / "e.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("id=\"groundtruth\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"estimate\""), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(EvalCli, EurocGroundTruthAgainstMovedEstimateAtTwentyHz) {
  // 200 Hz EuRoC CSV ground truth, 20 Hz TUM estimate offset by 2.5 ms and moved rigidly.
  const fs::path dir = scratchDir("eval_cli_moved");
  writeEurocCsv(dir / "gt.csv", linearMotion, 2001, 5'000'000);
  const Eigen::Matrix3d R_tilt =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 0.5, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(2.0, -1.0, 0.5);
  writeTum(dir / "est.txt", linearMotion, 200, 50'000'000, 2'500'000, R_tilt, t);
  const std::string base =
      "eval -g " + q(dir / "gt.csv") + " -e " + q(dir / "est.txt") + " --json " + q(dir / "j.json");

  const auto se3 = runDsvio(base + " --align se3", "eval_moved");
  ASSERT_EQ(se3.exit_code, 0) << se3.err;
  const auto j = readJson(dir / "j.json");
  EXPECT_EQ(j["matched"], 200);
  EXPECT_EQ(j["groundtruth_poses"], 2001);
  EXPECT_LT(j["ate_rmse_m"].get<double>(), 1e-6);
  EXPECT_LT(j["rot_rmse_deg"].get<double>(), 1e-5);

  // posyaw cannot undo a tilt about a non-vertical axis; none undoes nothing.
  const auto posyaw = runDsvio(base + " --align posyaw", "eval_moved");
  ASSERT_EQ(posyaw.exit_code, 0) << posyaw.err;
  const auto jp = readJson(dir / "j.json");
  EXPECT_EQ(jp["align"], "posyaw");
  EXPECT_GT(jp["ate_rmse_m"].get<double>(), 0.05);
  EXPECT_GT(jp["rot_rmse_deg"].get<double>(), 5.0);
  const auto none = runDsvio(base + " --align none", "eval_moved");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_GT(readJson(dir / "j.json")["ate_rmse_m"].get<double>(), 1.0);

  // A 2 ms tolerance leaves no ground truth within reach of stamps 2.5 ms off the 200 Hz grid.
  fs::remove(dir / "j.json");
  const auto tight = runDsvio(base + " --tolerance-ms 2", "eval_moved");
  expectOneLineError(tight, "no timestamp overlap");
  EXPECT_FALSE(fs::exists(dir / "j.json"));
}

TEST(EvalCli, Sim3ReportsScale) {
  const fs::path dir = scratchDir("eval_cli_sim3");
  writeTum(dir / "gt.txt", linearMotion, 300, 50'000'000, 0);
  writeTum(dir / "est.txt", linearMotion, 300, 50'000'000, 0, Eigen::Matrix3d::Identity(),
           Eigen::Vector3d::Zero(), 0.5);
  const auto r = runDsvio("eval -g " + q(dir / "gt.txt") + " -e " + q(dir / "est.txt") +
                              " --align sim3 --json " + q(dir / "j.json"),
                          "eval_sim3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = readJson(dir / "j.json");
  EXPECT_NEAR(j["scale"].get<double>(), 2.0, 1e-9);
  EXPECT_LT(j["ate_rmse_m"].get<double>(), 1e-9);
  EXPECT_NE(r.out.find("scale 2.000000"), std::string::npos) << r.out;
}

TEST(EvalCli, BadInputGivesOneLineErrorAndNoOutputFiles) {
  const fs::path dir = scratchDir("eval_cli_bad");
  writeTum(dir / "gt.txt", linearMotion, 100, 50'000'000, 0);
  const std::string outputs = " --json " + q(dir / "j.json") + " --plot " + q(dir / "p.svg");
  auto run = [&](const fs::path& gt, const fs::path& est) {
    return runDsvio("eval -g " + q(gt) + " -e " + q(est) + outputs, "eval_bad");
  };

  expectOneLineError(run(dir / "gt.txt", dir / "missing.txt"), (dir / "missing.txt").string());
  expectOneLineError(run(dir / "missing_gt.csv", dir / "gt.txt"),
                     (dir / "missing_gt.csv").string());

  { std::ofstream(dir / "empty.txt") << "# only a comment\n"; }
  expectOneLineError(run(dir / "gt.txt", dir / "empty.txt"), (dir / "empty.txt").string());

  {
    std::ofstream(dir / "bad.txt") << "1403636580.0 0 0 0 0 0 0 1\n1403636580.1 0 zero 0 0 0 0 1\n";
  }
  expectOneLineError(run(dir / "gt.txt", dir / "bad.txt"), (dir / "bad.txt").string() + ":2");

  // Ten seconds later: no overlap; the message names both files and both spans.
  writeTum(dir / "late.txt", linearMotion, 100, 50'000'000, 10'000'000'000LL);
  const auto late = run(dir / "gt.txt", dir / "late.txt");
  expectOneLineError(late,
                     "no timestamp overlap between estimate and ground truth (estimate spans");
  EXPECT_NE(late.err.find((dir / "late.txt").string() + " vs " + (dir / "gt.txt").string()),
            std::string::npos)
      << late.err;

  // Two matched poses cannot fix a rigid alignment.
  writeTum(dir / "two.txt", linearMotion, 2, 50'000'000, 0);
  expectOneLineError(run(dir / "gt.txt", dir / "two.txt"), "needs at least 3 matched poses, got 2");

  EXPECT_FALSE(fs::exists(dir / "j.json"));
  EXPECT_FALSE(fs::exists(dir / "p.svg"));
}

TEST(EvalCli, HelpDescribesTheOptions) {
  const auto r = runDsvio("eval --help", "eval_help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt :
       {"--groundtruth", "--estimate", "--align", "--tolerance-ms", "--json", "--plot", "posyaw"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
}

}  // namespace
}  // namespace dsvio::test
