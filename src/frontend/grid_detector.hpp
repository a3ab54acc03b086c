// New features on a regular grid of cells, only in cells that the surviving tracks leave thin, and
// never closer than min_distance_px to an existing feature or to each other. Even coverage of the
// image keeps the estimator's geometry well conditioned; topping up only thin cells keeps the
// detection cost proportional to what was lost.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "frontend/tracker_config.hpp"

namespace dsvio::frontend {

// Cell layout over an image (rows x cols cells of equal size; the last row/column absorbs the
// remainder).
class FeatureGrid {
 public:
  FeatureGrid(int width, int height, int rows, int cols);
  int numCells() const { return rows_ * cols_; }
  int cellOf(const cv::Point2f& pt) const;  // -1 outside the image
  cv::Rect cellRect(int cell) const;

 private:
  int width_, height_, rows_, cols_;
};

struct DetectedCorner {
  cv::Point2f pt;
  float score = 0.0f;  // min eigenvalue (Shi-Tomasi) or FAST response
  int cell = -1;
};

// Corners in thin cells (fewer than config.min_features_per_cell of `existing`), at most
// max_features_per_cell minus the cell's count per cell, strongest first, ordered by cell. Cells
// flagged in `skip` (one flag per cell, may be empty) are left alone; the cells searched are
// flagged in `searched` when given.
std::vector<DetectedCorner> detectOnGrid(const cv::Mat& image,
                                         const std::vector<cv::Point2f>& existing,
                                         const TrackerConfig& config,
                                         const std::vector<std::uint8_t>& skip = {},
                                         std::vector<std::uint8_t>* searched = nullptr);

}  // namespace dsvio::frontend
