dsvio_layer(io
  SOURCES csv.cpp trajectory_io.cpp yaml_util.cpp calibration_euroc.cpp
          calibration_kalibr.cpp euroc_dataset.cpp image_file.cpp
          dataset_summary.cpp estimator_config.cpp
  DEPS dsvio_camera dsvio_core yaml-cpp opencv_core opencv_imgcodecs)
