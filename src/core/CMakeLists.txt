dsvio_layer(core
  SOURCES status.cpp time.cpp rotation.cpp feature_ray.cpp log.cpp text_file.cpp pose_interpolation.cpp
  DEPS Eigen3::Eigen spdlog::spdlog fmt::fmt)
