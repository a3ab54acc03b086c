// Bridges core's OpenCV-free ImageU8 to cv::Mat without copying, and checks that a stereo frame is
// usable with a calibration before the tracker touches it.
#pragma once

#include <opencv2/core.hpp>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::frontend {

// A read-only CV_8UC1 header over the image's pixels (no copy; valid while `image` lives and is not
// resized). The caller must not write through it.
cv::Mat asMat(const ImageU8& image);

// Both images present, buffers of width*height bytes, and of the calibrated resolution.
// Errors read "frame <t_ns>: ...".
Status checkStereoImages(const StereoImages& images, const StereoRigCalibration& rig);

}  // namespace dsvio::frontend
