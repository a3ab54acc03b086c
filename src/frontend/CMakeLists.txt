# Frontend layer (DESIGN.md §2): stereo KLT tracker -> FeatureMeasurements, and the track scoring
# used by `dsvio track`. Depends on core and camera (and OpenCV), never on the estimator.
dsvio_layer(frontend
  SOURCES
    tracker_config.cpp
    image_view.cpp
    photometric.cpp
    klt.cpp
    grid_detector.cpp
    gyro_prediction.cpp
    stereo_geometry.cpp
    two_point_ransac.cpp
    motion_refinement.cpp
    stereo_tracker.cpp
    stereo_tracker_steps.cpp
    track_scoring.cpp
    epipolar_field.cpp
    track_statistics.cpp
    track_drawing.cpp
    warm_up.cpp
  DEPS
    dsvio_io
    dsvio_camera
    dsvio_core
    opencv_core
    opencv_imgproc
    opencv_video
    opencv_features2d)
