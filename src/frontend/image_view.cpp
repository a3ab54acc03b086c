#include "frontend/image_view.hpp"

#include <string>

namespace dsvio::frontend {

cv::Mat asMat(const ImageU8& image) {
  if (image.empty()) return cv::Mat();
  // cv::Mat has no const-data constructor; the header is only ever read (documented contract).
  return cv::Mat(image.height, image.width, CV_8UC1,
                 const_cast<std::uint8_t*>(image.pixels.data()));  // NOLINT
}

namespace {
Status checkOne(const ImageU8& image, const CameraIntrinsics& K, const std::string& where,
                const char* name) {
  if (image.empty()) return makeError(where, std::string(name) + " image is missing or empty");
  if (image.pixels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height)) {
    return makeError(where, std::string(name) + " image buffer holds " +
                                std::to_string(image.pixels.size()) + " bytes, expected " +
                                std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  if (image.width != K.width || image.height != K.height) {
    return makeError(where, std::string(name) + " image is " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " but the calibration says " +
                                std::to_string(K.width) + "x" + std::to_string(K.height));
  }
  return Status::ok();
}
}  // namespace

Status checkStereoImages(const StereoImages& images, const StereoRigCalibration& rig) {
  const std::string where = "frame " + std::to_string(images.t_ns);
  DSVIO_RETURN_IF_ERROR(checkOne(images.left, rig.cam0, where, "left (cam0)"));
  if (images.right.empty()) return Status::ok();  // cam1 absent: a monocular frame
  DSVIO_RETURN_IF_ERROR(checkOne(images.right, rig.cam1, where, "right (cam1)"));
  return Status::ok();
}

}  // namespace dsvio::frontend
