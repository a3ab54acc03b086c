# Faults layer (DESIGN.md §2): a copy of a EuRoC ASL dataset with faults injected (`dsvio corrupt`).
# It reads and writes datasets through io and needs nothing of the simulator or the estimator.
dsvio_layer(faults
  SOURCES
    faults_spec.cpp
    faults_filter.cpp
    faults_work.cpp
  DEPS
    dsvio_io
    dsvio_core)
