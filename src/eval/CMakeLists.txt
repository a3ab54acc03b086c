dsvio_layer(eval
  SOURCES associate.cpp align.cpp metrics.cpp evaluate.cpp report.cpp svg_plot.cpp
  DEPS dsvio_core nlohmann_json::nlohmann_json)
