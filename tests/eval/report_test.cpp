#include "eval/report.hpp"

#include <gtest/gtest.h>

#include <set>

namespace dsvio::eval {
namespace {

EvalReport sampleReport(AlignMode mode) {
  EvalReport r;
  r.align = mode;
  r.scale = 0.98;
  r.estimate_poses = 200;
  r.groundtruth_poses = 2000;
  r.matched = 199;
  r.ate_rmse_m = 0.1;
  r.ate_mean_m = 0.09;
  r.ate_median_m = 0.08;
  r.ate_max_m = 0.3;
  r.rot_rmse_deg = 1.5;
  r.tilt_rmse_deg = 0.25;
  RpeSegment s;
  s.segment_m = 1.0;
  s.count = 150;
  s.trans_rmse_m = 0.02;
  s.trans_mean_m = 0.018;
  s.trans_median_m = 0.017;
  s.trans_pct = 1.8;
  s.rot_rmse_deg = 0.4;
  r.rpe = {s};
  return r;
}

std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

TEST(Report, JsonHasExactlyTheDocumentedKeys) {
  const nlohmann::json j = sampleReport(AlignMode::kSe3).toJson();
  EXPECT_EQ(keys(j), (std::set<std::string>{"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m",
                                            "rot_rmse_deg", "tilt_rmse_deg", "rpe", "matched",
                                            "align", "estimate_poses", "groundtruth_poses"}));
  EXPECT_EQ(j["align"], "se3");
  EXPECT_EQ(j["matched"], 199);
  EXPECT_DOUBLE_EQ(j["ate_rmse_m"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["tilt_rmse_deg"].get<double>(), 0.25);
  ASSERT_EQ(j["rpe"].size(), 1u);
  EXPECT_EQ(keys(j["rpe"][0]),
            (std::set<std::string>{"segment_m", "count", "trans_rmse_m", "trans_mean_m",
                                   "trans_median_m", "trans_pct", "rot_rmse_deg"}));
  EXPECT_EQ(j["rpe"][0]["count"], 150);
  EXPECT_DOUBLE_EQ(j["rpe"][0]["trans_pct"].get<double>(), 1.8);
}

TEST(Report, ScaleOnlyForSim3) {
  const nlohmann::json j = sampleReport(AlignMode::kSim3).toJson();
  EXPECT_EQ(j["align"], "sim3");
  EXPECT_DOUBLE_EQ(j["scale"].get<double>(), 0.98);
  EXPECT_FALSE(sampleReport(AlignMode::kPosYaw).toJson().contains("scale"));
}

TEST(Report, TableShowsTheFigures) {
  const std::string t = formatReportTable(sampleReport(AlignMode::kSim3));
  EXPECT_NE(t.find("matched 199"), std::string::npos) << t;
  EXPECT_NE(t.find("rmse 0.1000"), std::string::npos) << t;
  EXPECT_NE(t.find("scale 0.980000"), std::string::npos) << t;
  EXPECT_NE(t.find("1.800"), std::string::npos) << t;
  EXPECT_EQ(t.back(), '\n');
}

}  // namespace
}  // namespace dsvio::eval
