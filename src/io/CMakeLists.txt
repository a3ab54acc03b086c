find_package(Threads REQUIRED)  # stereo_prefetch.cpp
find_package(PNG REQUIRED)      # png_codec.cpp (libpng-dev), instead of OpenCV imgcodecs
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # png_gray8.cpp
dsvio_layer(io
  SOURCES csv.cpp trajectory_io.cpp yaml_util.cpp calibration_euroc.cpp
          calibration_kalibr.cpp euroc_dataset.cpp image_file.cpp
          dataset_summary.cpp config_schema.cpp stereo_prefetch.cpp png_codec.cpp png_gray8.cpp euroc_rows.cpp euroc_dataset_stream.cpp stereo_pairing.cpp
  DEPS dsvio_camera dsvio_core yaml-cpp opencv_core PNG::PNG ZLIB::ZLIB PkgConfig::LIBDEFLATE Threads::Threads)
