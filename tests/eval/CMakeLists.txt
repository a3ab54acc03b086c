dsvio_test(eval_test
  SOURCES associate_test.cpp align_test.cpp metrics_test.cpp report_test.cpp svg_plot_test.cpp
  DEPS dsvio_eval
  LABELS unit)
