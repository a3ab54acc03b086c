# Fault SPEC parsing and the dataset filter (FaultSpec.*, FaultFilter.*). The filter's input is a
# small rendered sequence (robustness/robustness_shared.hpp), hence the sim layer; no real data.
dsvio_test(faults_test
  SOURCES
    faults_spec_test.cpp
    faults_filter_test.cpp
  DEPS
    dsvio_faults
    dsvio_sim
    dsvio_io
  LABELS
    unit)
