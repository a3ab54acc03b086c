#include "run_json.hpp"

#include "run_calibration.hpp"

namespace dsvio::app {
namespace {

nlohmann::ordered_json estimatorJson(const estimator::EstimatorStats& s, double focal_px) {
  return {{"frames", s.frames},
          {"imu_samples", s.imu_samples},
          {"imu_rejected", s.imu_rejected},
          {"imu_gaps", s.imu_gaps},
          {"frames_rejected", s.frames_rejected},
          {"observations_rejected", s.observations_rejected},
          {"features_used", s.features_used},
          {"features_rejected_gating", s.features_rejected_gating},
          {"features_rejected_triangulation", s.features_rejected_triangulation},
          {"features_too_short", s.features_too_short},
          {"updates", s.updates},
          {"updates_failed", s.updates_failed},
          {"clones_removed", s.clones_removed},
          {"features_deferred", s.features_deferred},
          {"feature_sigma_px", s.feature_sigma * focal_px},  // at the end (measured or configured)
          {"slam",
           {{"promoted", s.slam.promoted},
            {"observations_used", s.slam.observations_used},
            {"rejected_gating", s.slam.rejected_gating},
            {"marginalized", s.slam.marginalized},
            {"updates_failed", s.slam.updates_failed},
            {"landmarks", s.slam.landmarks}}}};
}

// The re-initialized state after a reset: when, from which trusted pose, its pose covariance.
nlohmann::ordered_json handoverJson(const pipeline::ResetHandover& h) {
  const auto& P = h.pose_covariance;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int i = 0; i < 6; ++i) {
    rows.push_back(nlohmann::ordered_json::array());
    for (int k = 0; k < 6; ++k) rows.back().push_back(P(i, k));
  }
  nlohmann::ordered_json j = {{"t", formatNsAsSeconds(h.t_ns)}, {"anchored", h.anchored}};
  if (h.anchored) {
    j["anchor_t"] = formatNsAsSeconds(h.anchor_t_ns);
    j["gap_s"] = nsToSec(h.t_ns - h.anchor_t_ns);
  }
  j["position_std_m"] = {std::sqrt(P(3, 3)), std::sqrt(P(4, 4)), std::sqrt(P(5, 5))};
  j["orientation_std_deg"] = {std::sqrt(P(0, 0)) * kRadToDeg, std::sqrt(P(1, 1)) * kRadToDeg,
                              std::sqrt(P(2, 2)) * kRadToDeg};
  j["pose_covariance"] = rows;
  j["pose_covariance_note"] = "[rotation error in I (rad), position in G (m)]";
  return j;
}

nlohmann::ordered_json odometryJson(const pipeline::OdometryStats& s) {
  nlohmann::ordered_json resets = nlohmann::ordered_json::array();
  for (const auto& e : s.reset_events) {
    nlohmann::ordered_json event = {{"t", formatNsAsSeconds(e.t_ns)}, {"reason", e.reason}};
    if (e.handover) event["handover"] = handoverJson(*e.handover);
    resets.push_back(event);
  }
  nlohmann::ordered_json spans = nlohmann::ordered_json::array();
  for (const pipeline::InertialSpan& span : s.modes.inertialSpans()) {
    spans.push_back({{"start", formatNsAsSeconds(span.start_ns)},
                     {"end", formatNsAsSeconds(span.end_ns)},
                     {"duration_s", nsToSec(span.end_ns - span.start_ns)},
                     {"frames", span.frames}});
  }
  using pipeline::FrameMode;
  nlohmann::ordered_json modes = {{"visual", s.modes.frames(FrameMode::kVisual)},
                                  {"inertial", s.modes.frames(FrameMode::kInertial)},
                                  {"mono", s.modes.frames(FrameMode::kMono)},
                                  {"no_state", s.modes.frames(FrameMode::kNoState)}};
  return {{"imu_pushed", s.imu_pushed},
          {"imu_rejected_non_finite", s.imu_rejected_non_finite},
          {"imu_rejected_out_of_order", s.imu_rejected_out_of_order},
          {"frames_pushed", s.frames_pushed},
          {"frames_refused", s.frames_refused},
          {"frames_tracked", s.frames_tracked},
          {"frames_output", s.frames_output},
          {"frames_without_imu", s.frames_without_imu},
          {"frames_late", s.frames_late},
          {"frames_failed", s.frames_failed},
          {"initializations", s.initializations},
          {"reset_events", resets},
          {"frames_per_mode", modes},
          {"inertial_spans_note",
           "runs of at least " + std::to_string(pipeline::kMinListedInertialFrames) +
               " frames without a visual update, pose propagated on the IMU; the first " +
               std::to_string(pipeline::kMaxListedInertialSpans) + " listed"},
          {"inertial_span_count", s.modes.inertialSpanCount()},
          {"longest_inertial_frames", s.modes.longestInertialFrames()},
          {"inertial_spans", spans},
          {"frames_smoothed", s.frames_smoothed},
          {"max_smoothing_offset_m", s.max_smoothing_offset_m}};
}

// Frames and samples the run could not use, by cause (the fault-injection tests compare these).
nlohmann::ordered_json skippedJson(const pipeline::OdometryStats& s, size_t decode_failures) {
  return {{"imu_non_finite", s.imu_rejected_non_finite},
          {"imu_out_of_order", s.imu_rejected_out_of_order},
          {"frames_refused", s.frames_refused},
          {"frames_decode_failed", decode_failures},
          {"frames_without_imu", s.frames_without_imu},
          {"frames_late", s.frames_late},
          {"frames_failed", s.frames_failed}};
}

}  // namespace

void buildRunJson(const RunOptions& o, const pipeline::OdometryConfig& config,
                  const io::StereoSequence& dataset, RunResult* r) {
  nlohmann::ordered_json& j = r->json;
  if (o.bag.bag.empty()) {
    j["dataset"] = o.dataset.string();
  } else {
    j["bag"] = o.bag.bag.string();
  }
  j["calibration"] =
      calibrationJson(dataset.calibrationSource(), config, dataset.calibration(), r->calibration);
  j["config"] = o.config.empty() ? "built-in defaults (config/euroc.yaml)" : o.config.string();
  j["mode"] = pipeline::modeName(config);
  j["attitude"] = pipeline::toString(config.attitude.mode);
  j["clone_policy"] = pipeline::toString(config.msckf.clone_policy);
  j["init"] = pipeline::toString(config.init);
  if (config.init == pipeline::InitMode::kGroundTruth) {
    j["init_note"] = "initial state taken from the dataset's ground truth (evaluation only)";
  }
  if (r->odometry.first_init_method) {
    j["init_method"] = pipeline::toString(*r->odometry.first_init_method);
  }
  j["init_detail"] = r->odometry.last_init_message;
  j["frames"] = r->dataset_frames;
  j["poses_written"] = r->trajectory.size();
  const auto& s = r->odometry;
  if (s.initialized_at_ns && s.first_frame_ns) {
    j["initialized_at_s"] = nsToSec(*s.initialized_at_ns - *s.first_frame_ns);
    j["initialized_at_stamp"] = formatNsAsSeconds(*s.initialized_at_ns);
  } else {
    j["initialized_at_s"] = nullptr;
  }
  j["resets"] = s.resets;
  j["timing_ms"] = {{"frontend", toJson(r->frontend)},
                    {"estimator", toJson(r->estimator_time)},
                    {"frontend_plus_estimator", toJson(r->total)},
                    {"image_decode", toJson(r->decode)},
                    {"image_wait", toJson(r->decode_wait)}};
  j["timing_note"] =
      "wall time per frame on one thread; image decode is not in the stages (image_wait: how long "
      "the frame thread waited for a decoded pair; all of image_decode without prefetch)";
  j["prefetch"] = o.prefetch;
  j["timing_cpu_ms"] = {{"frontend", toJson(r->frontend_cpu)},
                        {"estimator", toJson(r->estimator_cpu)},
                        {"frontend_plus_estimator", toJson(r->total_cpu)}};
  // What a frame costs by how it was estimated (an inertial-only frame has no update).
  nlohmann::ordered_json per_mode = nlohmann::ordered_json::object();
  for (const auto& [mode, t] : r->total_cpu_per_mode) per_mode[mode] = toJson(t);
  j["timing_cpu_ms_per_mode"] = per_mode;
  j["wall_s"] = r->wall_s;
  j["process_cpu_s"] = r->process_cpu_s;
  j["shared_libraries_mapped"] = r->shared_libraries;
  j["peak_rss_mb"] = r->peak_rss_mb;
  j["peak_rss_after_open_mb"] = r->peak_rss_after_open_mb;  // the dataset index (CSV parsing)
  j["rss_end_mb"] = r->rss_end_mb;
  j["decode_failures"] = r->decode_failures;
  j["skipped"] = skippedJson(s, r->decode_failures);
  j["odometry"] = odometryJson(s);
  j["estimator"] = estimatorJson(r->estimator, pipeline::meanFocalPx(dataset.calibration()));
  if (r->ate_se3) {
    j["ate"] = {{"se3", r->ate_se3->report.toJson()}, {"posyaw", r->ate_posyaw->report.toJson()}};
  } else {
    j["ate"] = nullptr;
    j["ate_note"] = r->eval_problem;
  }
  if (!o.output.empty()) j["trajectory"] = o.output.string();
  if (!o.imu_rate_output.empty()) {
    j["imu_rate_output"] = o.imu_rate_output.string();
    j["imu_rate_poses"] = r->imu_rate_poses;
  }
  if (!o.mcap_output.empty()) {
    j["mcap"] = o.mcap_output.string();
    j["mcap_messages"] = r->mcap_messages;
  }
}

}  // namespace dsvio::app
