#include "estimator/dynamic_initializer.hpp"

namespace dsvio::estimator {

// Placeholder until the motion initializer lands: refuses to initialize, with the reason.
DynamicInitializer::DynamicInitializer(const DynamicInitConfig& config, const DynamicInitRig& rig)
    : config_(config), rig_(rig) {}

Status DynamicInitializer::addImu(const ImuSample& sample) {
  (void)sample;
  return Status::ok();
}

void DynamicInitializer::addFrame(const FeatureMeasurements& frame) { (void)frame; }

Expected<DynamicInitResult> DynamicInitializer::tryInitialize() {
  return makeError("estimator/dynamic_initializer", "dynamic initialization is not available yet");
}

void DynamicInitializer::clear() {}

}  // namespace dsvio::estimator
