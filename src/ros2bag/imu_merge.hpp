// One IMU stream from a gyroscope and an accelerometer published apart (RealSense cameras publish
// sensor_msgs/msg/Imu on two topics at different rates, one with only angular_velocity, one with
// only linear_acceleration). As the RealSense drivers' `unite_imu_method: linear_interpolation`:
// the output has the gyroscope's stamps and rates, and the accelerometer linearly interpolated to
// each of them; gyroscope samples outside the accelerometer's time span are dropped.
#pragma once

#include <vector>

#include "core/types.hpp"

namespace dsvio::ros2 {

// Both inputs strictly increasing in t_ns (the caller checks). Only `gyro`'s w_radps and
// `accel`'s a_mps2 are read. Empty when fewer than two accelerometer samples exist, or no
// gyroscope sample lies in their span.
std::vector<ImuSample> mergeGyroAccel(const std::vector<ImuSample>& gyro,
                                      const std::vector<ImuSample>& accel);

}  // namespace dsvio::ros2
