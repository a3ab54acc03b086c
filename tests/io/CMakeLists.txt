dsvio_test(io_test
  SOURCES csv_test.cpp trajectory_io_test.cpp calibration_yaml_test.cpp euroc_dataset_test.cpp
          dataset_summary_test.cpp config_schema_test.cpp stereo_prefetch_test.cpp
          euroc_stream_test.cpp png_gray8_test.cpp stereo_pairing_test.cpp
          calibration_models_test.cpp
  DEPS dsvio_io dsvio_eval
  LABELS unit)
# calibration_models_test reads the shipped config/rigs camchains.
target_compile_definitions(io_test PRIVATE DSVIO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The real EuRoC subsets through the io layer.
dsvio_test(io_real_data_test
  SOURCES euroc_real_data_test.cpp
  DEPS dsvio_io dsvio_eval
  LABELS real-data)

# Our PNG codec against OpenCV's (the two test binaries that map imgcodecs' libraries), on
# generated images and on the real EuRoC ones.
dsvio_test(png_codec_test
  SOURCES png_codec_test.cpp
  DEPS dsvio_io opencv_imgcodecs
  LABELS unit)
dsvio_test(png_codec_real_data_test
  SOURCES png_codec_real_data_test.cpp
  DEPS dsvio_io opencv_imgcodecs
  LABELS real-data)
