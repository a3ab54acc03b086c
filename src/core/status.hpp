// Errors as values. Library code never exits or throws across its API: a failing call returns a
// Status or an Expected<T> whose message is one line naming the file (and line) and the problem,
// e.g. "mav0/imu0/data.csv:17: timestamp 1403...392 is not after the previous one". Only apps/
// turn these into exit codes.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace dsvio {

struct Error {
  std::string message;
};

// Builds "<where>: <what>" or "<where>:<line>: <what>" (line <= 0 omits it).
Error makeError(const std::string& where, const std::string& what, long line = 0);

class [[nodiscard]] Status {
 public:
  Status() = default;                        // OK
  Status(Error e) : error_(std::move(e)) {}  // NOLINT(google-explicit-constructor): failure
  static Status ok() { return Status(); }

  bool isOk() const { return !error_.has_value(); }
  explicit operator bool() const { return isOk(); }
  const std::string& message() const;
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Expected(Error e) : data_(std::move(e)) {}      // NOLINT(google-explicit-constructor)

  bool isOk() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return isOk(); }

  T& value() & { return std::get<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { return std::get<Error>(data_); }
  const std::string& message() const { return error().message; }
  Status status() const { return isOk() ? Status::ok() : Status(error()); }

 private:
  std::variant<T, Error> data_;
};

}  // namespace dsvio

// Early return of a failed Status/Expected from a function that returns Status or Expected<U>.
#define DSVIO_RETURN_IF_ERROR(expr)                          \
  do {                                                       \
    auto dsvio_status_ = (expr);                             \
    if (!dsvio_status_.isOk()) return dsvio_status_.error(); \
  } while (0)
