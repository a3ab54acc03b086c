# Suite layer: evaluation suites over many sequences (rendered, replayed, recorded) and
# configurations, with other systems' trajectories as extra columns (`dsvio ablation`, benchmarks,
# tests). Above pipeline, sim and eval; only apps/ and tests use it.
dsvio_layer(suite
  SOURCES sequence_eval.cpp suite_sequences.cpp suite_run.cpp suite_report.cpp
  DEPS dsvio_pipeline dsvio_sim dsvio_eval dsvio_io dsvio_core nlohmann_json::nlohmann_json)
