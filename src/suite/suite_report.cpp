#include "suite/suite_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline/attitude_coupling.hpp"

namespace dsvio::suite {

namespace {

using json = nlohmann::ordered_json;

std::string text(double v, const char* format) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

bool usable(const Column& col, size_t n_configs) {
  return col.error.empty() && col.cells.size() == n_configs;
}

int baselineIndex(const SuiteResult& r) {
  for (size_t c = 0; c < r.configurations.size(); ++c) {
    if (r.configurations[c].baseline) return static_cast<int>(c);
  }
  return -1;
}

json cellJson(const Cell& c, bool ours) {
  json j = {{"ate_se3_m", number(c.ate_se3)},
            {"ate_posyaw_m", number(c.ate_posyaw)},
            {"ate_max_m", number(c.ate_max_m)},
            {"rot_rmse_deg", number(c.rot_rmse_deg)},
            {"tilt_rmse_deg", number(c.tilt_rmse_deg)},
            {"rpe_10m_m", number(c.rpe_m)},
            {"poses", c.poses},
            {"diverged", c.diverged}};
  if (ours) {
    j["poses_fraction"] = number(c.poses_fraction);
    j["ms_per_frame"] = number(c.ms.count > 0 ? c.ms.mean_ms : kNaN);
    j["ms_per_frame_p99"] = number(c.ms.count > 0 ? c.ms.p99_ms : kNaN);
    j["cpu_ms_per_frame"] = number(c.cpu_ms.count > 0 ? c.cpu_ms.mean_ms : kNaN);
    j["cpu_ms_per_frame_p99"] = number(c.cpu_ms.count > 0 ? c.cpu_ms.p99_ms : kNaN);
    j["resets"] = c.resets;
    j["initialized_at_s"] = number(c.initialized_at_s);
    if (!c.init_method.empty()) j["init_method"] = c.init_method;
  }
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

}  // namespace

std::vector<ConfigurationSummary> summarize(const SuiteResult& r) {
  const size_t n = r.configurations.size();
  const int base = baselineIndex(r);
  std::vector<ConfigurationSummary> out(n);
  for (size_t c = 0; c < n; ++c) {
    double sum = 0, ms = 0;
    int count = 0, n_ms = 0;
    bool complete = true;
    for (size_t k = 0; k < r.sequences.size(); ++k) {
      if (r.sequences[k].kind != SequenceKind::kSimulated || !usable(r.columns[k], n)) continue;
      const Cell& cell = r.columns[k].cells[c];
      if (cell.ms.count > 0) {
        ms += cell.ms.mean_ms;
        ++n_ms;
      }
      if (!std::isfinite(cell.ate_se3)) {
        complete = false;
        continue;
      }
      sum += cell.ate_se3;
      ++count;
      if (base < 0) continue;
      const Cell& b = r.columns[k].cells[static_cast<size_t>(base)];
      if (std::isfinite(b.ate_se3) && b.ate_se3 > 0) {
        const double ratio = cell.ate_se3 / b.ate_se3;
        out[c].worst_ratio =
            std::isfinite(out[c].worst_ratio) ? std::max(out[c].worst_ratio, ratio) : ratio;
        if (cell.ate_se3 > b.ate_se3) ++out[c].worse_than_baseline;
      }
    }
    out[c].sim_columns = count;
    if (count > 0 && complete) out[c].mean_sim_se3 = sum / count;
    if (n_ms > 0) out[c].mean_ms = ms / n_ms;
  }
  return out;
}

std::string ablationTable(const SuiteResult& r, const std::vector<ConfigurationSummary>& summary) {
  const int base = baselineIndex(r);
  const std::string base_name =
      base >= 0 ? r.configurations[static_cast<size_t>(base)].name : "baseline";
  std::string md = "| configuration |";
  std::string rule = "|---|";
  for (const SuiteSequence& s : r.sequences) {
    md += " " + s.name + " |";
    rule += "---|";
  }
  // The summary is over simulated sequences: left out of a suite without any.
  const bool simulated = std::any_of(r.sequences.begin(), r.sequences.end(), [](const auto& s) {
    return s.kind == SequenceKind::kSimulated;
  });
  if (simulated) {
    md += " mean sim ATE se3 | sim worse than " + base_name + " | worst ratio | mean ms |";
    rule += "---|---|---|---|";
  }
  md += "\n" + rule + "\n";
  for (size_t c = 0; c < r.configurations.size(); ++c) {
    md += "| " + r.configurations[c].name + " |";
    for (const Column& col : r.columns) {
      if (!usable(col, r.configurations.size())) {
        md += " error |";
        continue;
      }
      const Cell& cell = col.cells[c];
      md += " " + text(cell.ate_se3, "%.4f") + " / " + text(cell.ate_posyaw, "%.4f") + " / " +
            text(cell.ms.count > 0 ? cell.ms.mean_ms : kNaN, "%.2f") + " |";
    }
    if (!simulated) {
      md += "\n";
      continue;
    }
    const ConfigurationSummary& s = summary[c];
    md += " " + text(s.mean_sim_se3, "%.4f") + " | " + std::to_string(s.worse_than_baseline) + "/" +
          std::to_string(s.sim_columns) + " | " + text(s.worst_ratio, "%.3f") + " | " +
          text(s.mean_ms, "%.2f") + " |\n";
  }
  return md;
}

std::string paperTable(const SuiteResult& r, AteMetric metric) {
  std::string md = "| sequence |";
  std::string rule = "|---|";
  for (const SuiteConfiguration& c : r.configurations) {
    md += " " + c.name + " |";
    rule += "---|";
  }
  for (const EstimateSource& e : r.estimates) {
    md += " " + e.name + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  const auto value = [&](const Cell& c) {
    return text(metric == AteMetric::kSe3 ? c.ate_se3 : c.ate_posyaw, "%.4f");
  };
  for (size_t k = 0; k < r.sequences.size(); ++k) {
    const Column& col = r.columns[k];
    md += "| " + r.sequences[k].name + " |";
    for (size_t c = 0; c < r.configurations.size(); ++c) {
      md += " " + (c < col.cells.size() ? value(col.cells[c]) : std::string("error")) + " |";
    }
    for (size_t e = 0; e < r.estimates.size(); ++e) {
      md +=
          " " + (e < col.estimates.size() ? value(col.estimates[e]) : std::string("error")) + " |";
    }
    md += "\n";
  }
  return md;
}

std::string detailsTable(const SuiteResult& r) {
  std::string md =
      "| sequence | system | ATE se3 [m] | ATE posyaw [m] | RPE 10 m [m] | rot RMSE [deg] | tilt "
      "RMSE [deg] | ms mean / p99 | CPU ms mean / p99 | init [s] | init by | poses | resets | "
      "diverged | note |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto row = [&](const std::string& seq, const std::string& system, const Cell& c,
                       bool ours) {
    md += "| " + seq + " | " + system + " | " + text(c.ate_se3, "%.4f") + " | " +
          text(c.ate_posyaw, "%.4f") + " | " + text(c.rpe_m, "%.4f") + " | " +
          text(c.rot_rmse_deg, "%.2f") + " | " + text(c.tilt_rmse_deg, "%.2f") + " | ";
    if (ours) {
      const auto pair = [&](const TimingSummary& t) {
        return t.count > 0 ? text(t.mean_ms, "%.2f") + " / " + text(t.p99_ms, "%.2f") : "n/a";
      };
      md += pair(c.ms) + " | " + pair(c.cpu_ms) + " | " + text(c.initialized_at_s, "%.2f") + " | " +
            c.init_method + " | " + text(100.0 * c.poses_fraction, "%.1f%%") + " | " +
            std::to_string(c.resets) + " | ";
    } else {
      md += "- | - | - | - | " + std::to_string(c.poses) + " | - | ";
    }
    md += std::string(c.diverged ? "yes" : "no") + " | " + c.note + " |\n";
  };
  for (size_t k = 0; k < r.sequences.size(); ++k) {
    const Column& col = r.columns[k];
    const std::string& seq = r.sequences[k].name;
    if (!col.error.empty()) {
      md += "| " + seq + " | - | error: " + col.error + " |\n";
      continue;
    }
    for (size_t c = 0; c < col.cells.size(); ++c)
      row(seq, r.configurations[c].name, col.cells[c], true);
    for (size_t e = 0; e < col.estimates.size(); ++e) {
      row(seq, r.estimates[e].name, col.estimates[e], false);
    }
  }
  return md;
}

json suiteJson(const SuiteResult& r, const std::vector<ConfigurationSummary>& summary) {
  json j;
  json cj = json::array();
  for (size_t c = 0; c < r.configurations.size(); ++c) {
    const SuiteConfiguration& conf = r.configurations[c];
    const ConfigurationSummary& s = summary[c];
    cj.push_back(
        {{"name", conf.name},
         {"attitude", pipeline::toString(conf.config.attitude.mode)},
         {"clone_policy", conf.config.msckf.clone_policy == estimator::ClonePolicyKind::kKeyframe
                              ? "keyframe"
                              : "smsckf"},
         {"own_init", pipeline::toString(conf.config.init)},
         {"mean_sim_ate_se3_m", number(s.mean_sim_se3)},
         {"sim_sequences", s.sim_columns},
         {"sim_worse_than_smsckf", s.worse_than_baseline},
         {"worst_ratio_to_smsckf", number(s.worst_ratio)},
         {"mean_ms_per_frame", number(s.mean_ms)}});
  }
  j["configurations"] = cj;
  json ej = json::array();
  for (const EstimateSource& e : r.estimates) {
    ej.push_back({{"name", e.name}, {"dir", e.dir.string()}});
  }
  j["estimates"] = ej;
  json sj = json::array();
  for (size_t k = 0; k < r.sequences.size(); ++k) {
    const SuiteSequence& s = r.sequences[k];
    const Column& col = r.columns[k];
    json o = {{"name", s.name},
              {"kind", toString(s.kind)},
              {"init", toString(s.init)},
              {"path", s.dir.string()},
              {"frames", col.frames}};
    if (s.kind == SequenceKind::kSimulated) o["trajectory"] = s.source.string();
    if (s.kind == SequenceKind::kReplay) o["sensor_set"] = s.source.string();
    if (s.kind != SequenceKind::kRecorded) o["seed"] = s.seed;
    if (!col.error.empty()) o["error"] = col.error;
    json cells = json::object();
    for (size_t c = 0; c < col.cells.size(); ++c) {
      cells[r.configurations[c].name] = cellJson(col.cells[c], true);
    }
    o["results"] = cells;
    json est = json::object();
    for (size_t e = 0; e < col.estimates.size(); ++e) {
      est[r.estimates[e].name] = cellJson(col.estimates[e], false);
    }
    o["estimates"] = est;
    sj.push_back(o);
  }
  j["sequences"] = sj;
  return j;
}

}  // namespace dsvio::suite
