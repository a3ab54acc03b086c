#include "io/euroc_rows.hpp"

#include <cmath>
#include <utility>

namespace dsvio::io {
namespace {

const char* const kEurocGtColumns[17] = {"timestamp [ns]",
                                         "p_x [m]",
                                         "p_y [m]",
                                         "p_z [m]",
                                         "q_w",
                                         "q_x",
                                         "q_y",
                                         "q_z",
                                         "v_x [m/s]",
                                         "v_y [m/s]",
                                         "v_z [m/s]",
                                         "b_w_x [rad/s]",
                                         "b_w_y [rad/s]",
                                         "b_w_z [rad/s]",
                                         "b_a_x [m/s^2]",
                                         "b_a_y [m/s^2]",
                                         "b_a_z [m/s^2]"};
const char* const kImuColumns[7] = {"timestamp [ns]", "w_x [rad/s]", "w_y [rad/s]", "w_z [rad/s]",
                                    "a_x [m/s^2]",    "a_y [m/s^2]", "a_z [m/s^2]"};

}  // namespace

Expected<std::unique_ptr<EurocImuReader>> EurocImuReader::open(const std::filesystem::path& csv,
                                                               bool lenient) {
  auto reader = CsvReader::open(csv, CsvSeparator::kComma);
  if (!reader) return reader.error();
  return std::unique_ptr<EurocImuReader>(new EurocImuReader(std::move(*reader), lenient));
}

Status EurocImuReader::finish(bool* done) {
  *done = true;
  if (ended_) return Status::ok();
  ended_ = true;
  DSVIO_RETURN_IF_ERROR(reader_.status());
  DSVIO_RETURN_IF_ERROR(checkHasRows(table(), count_, "IMU samples"));
  if (kept_not_finite_ > 0 || kept_not_increasing_ > 0) {
    warnings_.push_back(table().where + ": " + std::to_string(kept_not_finite_) +
                        " row(s) not finite and " + std::to_string(kept_not_increasing_) +
                        " not after the previous row kept (the odometry skips them)");
  }
  return Status::ok();
}

Status EurocImuReader::next(ImuSample* sample, bool* done) {
  *done = false;
  CsvRow row;
  bool is_last = false;
  if (ended_ || !reader_.next(&row, &is_last)) return finish(done);
  const CsvTable& t = table();
  // A truncated file ends inside its last row: that row is left out when it does not parse.
  const bool may_be_truncated = lenient_ && is_last && row_index_ > 0 && t.last_row_unterminated;
  ++row_index_;
  const auto failed = [&](const Error& e) -> Status {
    if (!may_be_truncated) return e;
    warnings_.push_back(t.where + ":" + std::to_string(row.line) +
                        ": incomplete last row left out (truncated file?): " + e.message);
    return finish(done);
  };
  if (const Status st = checkColumnCount(t, row, 7); !st) return failed(st.error());
  auto t_ns = parseNsField(t, row, 0, kImuColumns[0]);
  if (!t_ns) return failed(t_ns.error());
  double v[6];
  bool finite = true;
  Status values;
  for (std::size_t k = 0; k < 6 && values; ++k) {
    if (lenient_ && parseDouble(row.fields[1 + k], &v[k]) && !std::isfinite(v[k])) {
      finite = false;
      continue;
    }
    auto value = parseDoubleField(t, row, 1 + k, kImuColumns[1 + k]);
    if (value) v[k] = *value;
    values = value.status();
  }
  if (!values) return failed(values.error());
  const Status increasing = checkIncreasingTime(t, row, count_ > 0, last_ns_, *t_ns);
  if (!increasing && !lenient_) return increasing.error();
  kept_not_finite_ += finite ? 0 : 1;
  kept_not_increasing_ += increasing ? 0 : 1;
  *sample = ImuSample{*t_ns, Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])};
  last_ns_ = *t_ns;
  ++count_;
  return Status::ok();
}

Expected<EurocGroundTruthReader> EurocGroundTruthReader::open(const std::filesystem::path& csv) {
  auto reader = CsvReader::open(csv, CsvSeparator::kComma);
  if (!reader) return reader.error();
  return EurocGroundTruthReader(std::move(*reader));
}

Status EurocGroundTruthReader::next(GroundTruthState* state, bool* done) {
  *done = false;
  const CsvTable& table = reader_.table();
  CsvRow row;
  if (!reader_.next(&row)) {
    *done = true;
    DSVIO_RETURN_IF_ERROR(reader_.status());
    return checkHasRows(table, count_, "ground-truth rows");
  }
  if (columns_ == 0) {
    DSVIO_RETURN_IF_ERROR(checkColumnCount(table, row, 8, 17));
    columns_ = row.fields.size();
  } else {
    DSVIO_RETURN_IF_ERROR(checkColumnCount(table, row, columns_));
  }
  auto t_ns = parseNsField(table, row, 0, kEurocGtColumns[0]);
  if (!t_ns) return t_ns.error();
  double v[16];
  DSVIO_RETURN_IF_ERROR(parseDoubleFields(table, row, 1, columns_ - 1, kEurocGtColumns, v));
  DSVIO_RETURN_IF_ERROR(checkIncreasingTime(table, row, count_ > 0, last_ns_, *t_ns));
  auto q = parseUnitQuaternion(table, row, v[3], v[4], v[5], v[6]);
  if (!q) return q.error();
  GroundTruthState s;
  s.t_ns = *t_ns;
  s.pose = Pose{*q, Eigen::Vector3d(v[0], v[1], v[2])};
  if (columns_ == 17) {
    s.v_IinG = Eigen::Vector3d(v[7], v[8], v[9]);
    s.b_g = Eigen::Vector3d(v[10], v[11], v[12]);
    s.b_a = Eigen::Vector3d(v[13], v[14], v[15]);
  }
  *state = std::move(s);
  last_ns_ = *t_ns;
  ++count_;
  return Status::ok();
}

}  // namespace dsvio::io
