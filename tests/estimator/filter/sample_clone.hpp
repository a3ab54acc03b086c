// A clone and a point in front of its left camera that the measurement tests linearize about.
#pragma once

#include <Eigen/Core>

#include "core/rotation.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::estimator {

inline CloneState sampleClone() {
  CloneState c;
  c.id = 4;
  c.q_GtoC0 = jplNormalize(QuatJpl(-0.4, 0.5, 0.5, 0.55));
  c.p_C0inG = Eigen::Vector3d(0.5, -1.0, 1.2);
  c.q_GtoC0_null = c.q_GtoC0;
  c.p_C0inG_null = c.p_C0inG;
  return c;
}

// A point 4 m in front of the clone's left camera, a little off axis.
inline Eigen::Vector3d pointInFront(const CloneState& c) {
  return jplToRot(c.q_GtoC0).transpose() * Eigen::Vector3d(0.4, -0.3, 4.0) + c.p_C0inG;
}

}  // namespace dsvio::estimator
