dsvio_test(pipeline_test
  SOURCES odometry_test.cpp odometry_outputs_test.cpp reset_anchor_test.cpp config_test.cpp groundtruth_init_test.cpp visual_stillness_test.cpp
          refined_calibration_test.cpp calibration_warnings_test.cpp presets_test.cpp run_config_test.cpp output_continuity_test.cpp
  DEPS dsvio_pipeline dsvio_sim dsvio_eval dsvio_io
  LABELS unit)
# config_test reads the shipped config/euroc.yaml.
target_compile_definitions(pipeline_test PRIVATE DSVIO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Odometry end to end: a 60 s rendered sequence and runs on the real MH_01 and V1_01 subsets.
dsvio_test(pipeline_end_to_end_test
  SOURCES dataset_runner.cpp
          end_to_end_test.cpp cascade_real_test.cpp online_calib_real_test.cpp
  DEPS dsvio_pipeline dsvio_sim dsvio_eval dsvio_io
  LABELS real-data slow)

# Initialization in motion: rendered moving/still starts and the real MH_01 subset.
dsvio_test(dynamic_init_pipeline_test
  SOURCES dynamic_init_pipeline_test.cpp dataset_runner.cpp
  DEPS dsvio_pipeline dsvio_sim dsvio_eval dsvio_io
  LABELS real-data slow)

# Every kind of start: still, hand-held, hover, moving, turning in place.
dsvio_test(start_kinds_test
  SOURCES start_kinds_test.cpp dataset_runner.cpp
  DEPS dsvio_pipeline dsvio_sim dsvio_eval dsvio_io
  LABELS unit)

# DS-VIO couplings on the estimator's synthetic world (tests/estimator/sim_world, sim_runner).
dsvio_test(attitude_coupling_test
  SOURCES attitude_coupling_test.cpp ${PROJECT_SOURCE_DIR}/tests/estimator/sim_runner.cpp
  DEPS dsvio_pipeline dsvio_test_sim_world
  LABELS slow)
target_include_directories(attitude_coupling_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
