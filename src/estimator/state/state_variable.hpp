// A variable of the filter's error state: one kind of state (the IMU, a camera clone, a landmark,
// a calibration parameter, ...) is one type derived from StateVariable, holding its mean and
// applying its own correction. The covariance (state_covariance.hpp) gives each variable its place
// and keeps it current as variables come and go; nothing else does index arithmetic. A new kind of
// state is a new type: the covariance and the updates never learn its name.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace dsvio::estimator {

class StateVariable {
 public:
  virtual ~StateVariable() = default;
  StateVariable(const StateVariable&) = delete;
  StateVariable& operator=(const StateVariable&) = delete;

  int dim() const { return dim_; }
  // Where the variable's error starts in the covariance; -1 while it is in none.
  int offset() const { return offset_; }
  bool inState() const { return offset_ >= 0; }

  // Applies an error-state correction of dim() entries to the mean (⊞).
  virtual void applyCorrection(const Eigen::Ref<const Eigen::VectorXd>& dx) = 0;
  // Whether the mean is finite (health checks).
  virtual bool finite() const = 0;

 protected:
  explicit StateVariable(int dim) : dim_(dim) {}

 private:
  friend class StateCovariance;
  int dim_;
  int offset_ = -1;
};

// The variables an update or a marginal touches, in the order of its Jacobian's columns.
using VariableList = std::vector<const StateVariable*>;

}  // namespace dsvio::estimator
