#include "frontend/track_drawing.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "camera/camera_model.hpp"
#include "frontend/image_view.hpp"
#include "io/png_codec.hpp"

namespace dsvio::frontend {

TrackDrawer::TrackDrawer(const StereoRigCalibration& rig, int trail_frames)
    : rig_(rig), trail_frames_(std::max(1, trail_frames)) {}

namespace {
cv::Point2f px(const CameraModel& cam, const Eigen::Vector3d& ray) {
  const Eigen::Vector2d uv = cam.project(ray).value_or(Eigen::Vector2d(-1.0, -1.0));
  return {static_cast<float>(uv.x()), static_cast<float>(uv.y())};
}
// Young tracks red, old ones green.
cv::Scalar ageColour(int age) {
  const double a = std::min(1.0, static_cast<double>(age - 1) / 10.0);
  return {0.0, 255.0 * a, 255.0 * (1.0 - a)};
}
}  // namespace

cv::Mat TrackDrawer::draw(const StereoImages& images, const FeatureMeasurements& m) {
  const CameraModel cam0(rig_.cam0), cam1(rig_.cam1);
  const cv::Mat left = asMat(images.left), right = asMat(images.right);
  const int w = std::max(left.cols, 1), h = std::max(std::max(left.rows, right.rows), 1);
  cv::Mat gray(h, w + std::max(right.cols, 1), CV_8U, cv::Scalar(0));
  if (!left.empty()) left.copyTo(gray(cv::Rect(0, 0, left.cols, left.rows)));
  if (!right.empty()) right.copyTo(gray(cv::Rect(w, 0, right.cols, right.rows)));
  cv::Mat out;
  cv::cvtColor(gray, out, cv::COLOR_GRAY2BGR);

  std::map<std::uint64_t, std::deque<cv::Point2f>> trails;
  std::map<std::uint64_t, int> ages;
  for (const auto& f : m.features) {
    auto trail = trails_.count(f.id) ? trails_[f.id] : std::deque<cv::Point2f>{};
    const cv::Point2f p0 = px(cam0, f.ray0);
    const cv::Point2f p1 = px(cam1, f.ray1) + cv::Point2f(static_cast<float>(w), 0.0f);
    trail.push_back(p0);
    while (static_cast<int>(trail.size()) > trail_frames_) trail.pop_front();
    const int age = (age_.count(f.id) ? age_[f.id] : 0) + 1;
    const cv::Scalar colour = ageColour(age);
    for (size_t k = 1; k < trail.size(); ++k) {
      cv::line(out, trail[k - 1], trail[k], colour, 1, cv::LINE_AA);
    }
    cv::circle(out, p0, 2, colour, cv::FILLED, cv::LINE_AA);
    cv::circle(out, p1, 2, colour, cv::FILLED, cv::LINE_AA);
    trails[f.id] = std::move(trail);
    ages[f.id] = age;
  }
  trails_ = std::move(trails);
  age_ = std::move(ages);
  cv::putText(out, std::to_string(m.features.size()) + " features", cv::Point(8, 20),
              cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
  return out;
}

Status writePng(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return makeError(path.string(), "cannot write PNG: not an 8-bit gray or BGR image");
  }
  return io::writePng(path, image.data, image.cols, image.rows, image.channels(), image.step);
}

}  // namespace dsvio::frontend
