#include "frontend/grid_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace dsvio::frontend {

FeatureGrid::FeatureGrid(int width, int height, int rows, int cols)
    : width_(width), height_(height), rows_(rows), cols_(cols) {}

int FeatureGrid::cellOf(const cv::Point2f& pt) const {
  if (!(pt.x >= 0.0f && pt.y >= 0.0f && pt.x < width_ && pt.y < height_)) return -1;
  const int cw = width_ / cols_, ch = height_ / rows_;
  const int c = std::min(static_cast<int>(pt.x) / cw, cols_ - 1);
  const int r = std::min(static_cast<int>(pt.y) / ch, rows_ - 1);
  return r * cols_ + c;
}

cv::Rect FeatureGrid::cellRect(int cell) const {
  const int cw = width_ / cols_, ch = height_ / rows_;
  const int r = cell / cols_, c = cell % cols_;
  const int x0 = c * cw, y0 = r * ch;
  const int x1 = c == cols_ - 1 ? width_ : x0 + cw;
  const int y1 = r == rows_ - 1 ? height_ : y0 + ch;
  return {x0, y0, x1 - x0, y1 - y0};
}

namespace {
constexpr int kPad = 4;  // context around a cell so derivatives and FAST see across its edges

// Candidate corners of one cell: local maxima of the score inside `inner`, not masked out.
void cellCandidates(const cv::Mat& image, const cv::Mat& free_mask, const cv::Rect& inner,
                    const TrackerConfig& config, std::vector<DetectedCorner>& out) {
  const cv::Rect padded = (inner + cv::Size(2 * kPad, 2 * kPad) - cv::Point(kPad, kPad)) &
                          cv::Rect(0, 0, image.cols, image.rows);
  const cv::Mat patch = image(padded);
  if (config.detector == DetectorType::kFast) {
    std::vector<cv::KeyPoint> kps;
    cv::FAST(patch, kps, config.fast_threshold, true);
    for (const auto& kp : kps) {
      const cv::Point2f pt(kp.pt.x + padded.x, kp.pt.y + padded.y);
      const cv::Point ip(static_cast<int>(pt.x), static_cast<int>(pt.y));
      if (!inner.contains(ip) || free_mask.at<std::uint8_t>(ip) == 0) continue;
      out.push_back({pt, kp.response, -1});
    }
    return;
  }
  cv::Mat eig;
  cv::cornerMinEigenVal(patch, eig, 3, 3);
  double max_val = 0.0;
  cv::minMaxLoc(eig(inner - padded.tl()), nullptr, &max_val);
  const float thr = static_cast<float>(
      std::max(config.shi_tomasi_quality * max_val, config.shi_tomasi_min_eigen));
  cv::Mat dilated;
  cv::dilate(eig, dilated, cv::Mat());
  for (int y = inner.y; y < inner.y + inner.height; ++y) {
    const float* e = eig.ptr<float>(y - padded.y);
    const float* d = dilated.ptr<float>(y - padded.y);
    const std::uint8_t* m = free_mask.ptr<std::uint8_t>(y);
    for (int x = inner.x; x < inner.x + inner.width; ++x) {
      const float v = e[x - padded.x];
      if (v >= thr && v >= d[x - padded.x] && m[x] != 0) {
        out.push_back({cv::Point2f(static_cast<float>(x), static_cast<float>(y)), v, -1});
      }
    }
  }
}
}  // namespace

std::vector<DetectedCorner> detectOnGrid(const cv::Mat& image,
                                         const std::vector<cv::Point2f>& existing,
                                         const TrackerConfig& config,
                                         const std::vector<std::uint8_t>& skip,
                                         std::vector<std::uint8_t>* searched) {
  std::vector<DetectedCorner> result;
  const FeatureGrid grid(image.cols, image.rows, config.grid_rows, config.grid_cols);
  const size_t cells = static_cast<size_t>(grid.numCells());
  if (searched) searched->assign(cells, 0);
  if (image.empty()) return result;
  std::vector<int> count(cells, 0);
  for (const auto& p : existing) {
    const int c = grid.cellOf(p);
    if (c >= 0) ++count[static_cast<size_t>(c)];
  }
  std::vector<std::uint8_t> thin(cells, 0);
  for (size_t c = 0; c < cells; ++c) {
    thin[c] = count[c] < config.min_features_per_cell && !(c < skip.size() && skip[c]);
  }
  if (std::none_of(thin.begin(), thin.end(), [](std::uint8_t t) { return t != 0; })) return result;

  // 255 where a new feature may go: away from existing ones and from the image border.
  cv::Mat free_mask(image.size(), CV_8U, cv::Scalar(0));
  const int b = static_cast<int>(std::ceil(config.border_px));
  const cv::Rect usable(b, b, image.cols - 2 * b, image.rows - 2 * b);
  if (usable.width <= 0 || usable.height <= 0) return result;
  free_mask(usable).setTo(255);
  const int radius = static_cast<int>(std::ceil(config.min_distance_px));
  for (const auto& p : existing) {
    cv::circle(free_mask, cv::Point(cvRound(p.x), cvRound(p.y)), radius, cv::Scalar(0), cv::FILLED);
  }

  const double min_d2 = config.min_distance_px * config.min_distance_px;
  for (int cell = 0; cell < grid.numCells(); ++cell) {
    if (!thin[static_cast<size_t>(cell)]) continue;
    const int want = config.max_features_per_cell - count[static_cast<size_t>(cell)];
    const cv::Rect inner = grid.cellRect(cell) & usable;
    if (inner.width <= 0 || inner.height <= 0 || want <= 0) continue;
    if (searched) (*searched)[static_cast<size_t>(cell)] = 1;
    std::vector<DetectedCorner> cand;
    cellCandidates(image, free_mask, inner, config, cand);
    // Strongest first; ties by position so the order never depends on the sort's stability.
    std::sort(cand.begin(), cand.end(), [](const DetectedCorner& a, const DetectedCorner& c) {
      if (a.score != c.score) return a.score > c.score;
      if (a.pt.y != c.pt.y) return a.pt.y < c.pt.y;
      return a.pt.x < c.pt.x;
    });
    const size_t first = result.size();
    for (const auto& c : cand) {
      bool far = true;
      for (size_t k = first; k < result.size() && far; ++k) {
        const cv::Point2f d = result[k].pt - c.pt;
        far = d.dot(d) >= min_d2;
      }
      if (!far) continue;
      result.push_back({c.pt, c.score, cell});
      // Later cells must keep their distance too.
      cv::circle(free_mask, cv::Point(cvRound(c.pt.x), cvRound(c.pt.y)), radius, cv::Scalar(0),
                 cv::FILLED);
      if (static_cast<int>(result.size() - first) >= want) break;
    }
  }
  return result;
}

}  // namespace dsvio::frontend
