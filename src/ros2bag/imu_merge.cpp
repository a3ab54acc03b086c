#include "ros2bag/imu_merge.hpp"

#include <cstddef>

namespace dsvio::ros2 {

std::vector<ImuSample> mergeGyroAccel(const std::vector<ImuSample>& gyro,
                                      const std::vector<ImuSample>& accel) {
  std::vector<ImuSample> out;
  if (accel.size() < 2) return out;
  out.reserve(gyro.size());
  std::size_t k = 0;  // accel[k].t_ns <= t_ns < accel[k + 1].t_ns, or k + 1 the last
  for (const ImuSample& g : gyro) {
    const TimeNs t_ns = g.t_ns;
    if (t_ns < accel.front().t_ns || t_ns > accel.back().t_ns) continue;
    while (k + 2 < accel.size() && accel[k + 1].t_ns <= t_ns) ++k;
    const ImuSample& a0 = accel[k];
    const ImuSample& a1 = accel[k + 1];
    // Integer nanoseconds until the division: exact at the ends of each interval.
    const double alpha =
        static_cast<double>(t_ns - a0.t_ns) / static_cast<double>(a1.t_ns - a0.t_ns);
    ImuSample s;
    s.t_ns = t_ns;
    s.w_radps = g.w_radps;
    s.a_mps2 = alpha == 1.0 ? a1.a_mps2 : a0.a_mps2 + alpha * (a1.a_mps2 - a0.a_mps2);
    out.push_back(s);
  }
  return out;
}

}  // namespace dsvio::ros2
