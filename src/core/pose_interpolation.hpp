// Interpolation of a pose between two stamped poses: linear in position, slerp in rotation, with
// the fraction taken from integer-ns differences (exact for any epoch). Used wherever ground truth
// is sampled at other times (evaluation, track scoring, ground-truth initialization).
#pragma once

#include "core/time.hpp"
#include "core/types.hpp"

namespace dsvio {

// Fraction of t_ns between ta_ns and tb_ns (0 when tb_ns <= ta_ns).
double interpolationFraction(TimeNs ta_ns, TimeNs tb_ns, TimeNs t_ns);

// Pose at fraction f between a (f = 0) and b (f = 1); the quaternion is normalized.
Pose interpolatePose(const Pose& a, const Pose& b, double f);

}  // namespace dsvio
