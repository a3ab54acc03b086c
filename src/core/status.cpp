#include "core/status.hpp"

namespace dsvio {

Error makeError(const std::string& where, const std::string& what, long line) {
  if (line > 0) return Error{where + ":" + std::to_string(line) + ": " + what};
  return Error{where + ": " + what};
}

const std::string& Status::message() const {
  static const std::string kEmpty;
  return error_ ? error_->message : kEmpty;
}

}  // namespace dsvio
