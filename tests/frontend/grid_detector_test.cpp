#include <gtest/gtest.h>

#include "frontend/grid_detector.hpp"
#include "synthetic_views.hpp"

namespace dsvio::frontend {
namespace {

cv::Mat scene() {
  cv::Mat t = test::makeTexture(752, 5), out;
  t(cv::Rect(0, 0, 752, 480)).convertTo(out, CV_8U);
  return out;
}

TEST(GridDetector, CellsAndCoordinates) {
  const FeatureGrid g(752, 480, 4, 5);
  EXPECT_EQ(g.numCells(), 20);
  EXPECT_EQ(g.cellOf({0.0f, 0.0f}), 0);
  EXPECT_EQ(g.cellOf({751.9f, 479.9f}), 19);
  EXPECT_EQ(g.cellOf({-0.1f, 3.0f}), -1);
  EXPECT_EQ(g.cellRect(19), cv::Rect(600, 360, 152, 120));  // last column absorbs the remainder
}

TEST(GridDetector, FillsCellsEvenlyWithSpacingAndBorder) {
  for (const auto type : {DetectorType::kFast, DetectorType::kShiTomasi}) {
    TrackerConfig c;
    c.detector = type;
    const auto corners = detectOnGrid(scene(), {}, c);
    const FeatureGrid g(752, 480, c.grid_rows, c.grid_cols);
    std::vector<int> per_cell(20, 0);
    for (size_t i = 0; i < corners.size(); ++i) {
      const auto& p = corners[i].pt;
      EXPECT_EQ(g.cellOf(p), corners[i].cell);
      ++per_cell[static_cast<size_t>(corners[i].cell)];
      EXPECT_GE(p.x, c.border_px);
      EXPECT_GE(p.y, c.border_px);
      EXPECT_LE(p.x, 751 - c.border_px);
      EXPECT_LE(p.y, 479 - c.border_px);
      for (size_t j = 0; j < i; ++j) {
        EXPECT_GE(cv::norm(corners[j].pt - p), c.min_distance_px) << toString(type);
      }
    }
    for (int n : per_cell) EXPECT_EQ(n, c.max_features_per_cell) << toString(type);
  }
}

TEST(GridDetector, OnlyThinCellsGetNewCornersAwayFromExistingOnes) {
  TrackerConfig c;
  const cv::Mat img = scene();
  const auto first = detectOnGrid(img, {}, c);
  // Keep every corner of cell 0 but only two of cell 7: only cell 7 is thin.
  std::vector<cv::Point2f> existing;
  int in7 = 0;
  for (const auto& d : first) {
    if (d.cell == 0) existing.push_back(d.pt);
    if (d.cell == 7 && in7++ < 2) existing.push_back(d.pt);
  }
  const auto more = detectOnGrid(img, existing, c);
  ASSERT_FALSE(more.empty());
  for (const auto& d : more) {
    EXPECT_NE(d.cell, 0);  // full
    for (const auto& e : existing) EXPECT_GE(cv::norm(e - d.pt), c.min_distance_px - 1.0);
  }
  int new7 = 0;
  for (const auto& d : more) new7 += d.cell == 7;
  EXPECT_EQ(new7, c.max_features_per_cell - 2);
  // Skipped cells are left alone.
  std::vector<std::uint8_t> skip(20, 1);
  EXPECT_TRUE(detectOnGrid(img, existing, c, skip).empty());
}

TEST(GridDetector, NothingOnUniformImages) {
  TrackerConfig c;
  for (const auto type : {DetectorType::kFast, DetectorType::kShiTomasi}) {
    c.detector = type;
    EXPECT_TRUE(detectOnGrid(cv::Mat(480, 752, CV_8U, cv::Scalar(0)), {}, c).empty());
    EXPECT_TRUE(detectOnGrid(cv::Mat(480, 752, CV_8U, cv::Scalar(255)), {}, c).empty());
  }
  EXPECT_TRUE(detectOnGrid(cv::Mat(), {}, c).empty());
}

}  // namespace
}  // namespace dsvio::frontend
