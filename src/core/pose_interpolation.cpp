#include "core/pose_interpolation.hpp"

namespace dsvio {

double interpolationFraction(TimeNs ta_ns, TimeNs tb_ns, TimeNs t_ns) {
  if (tb_ns <= ta_ns) return 0.0;
  return static_cast<double>(t_ns - ta_ns) / static_cast<double>(tb_ns - ta_ns);
}

Pose interpolatePose(const Pose& a, const Pose& b, double f) {
  Pose p;
  p.p_IinG = (1.0 - f) * a.p_IinG + f * b.p_IinG;
  p.q_ItoG = a.q_ItoG.normalized().slerp(f, b.q_ItoG.normalized()).normalized();
  return p;
}

}  // namespace dsvio
