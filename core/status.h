// SPDX-License-Identifier: MIT
// Runtime failures as values. A Status carries a message written for the user ("what is wrong,
// what to do"); StatusOr<T> carries either a value or such a Status. No exception crosses a
// per-frame loop or a library boundary: functions that can fail for reasons outside the
// programmer's control return one of these.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "core/check.h"

namespace gazebank {

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message), false); }

  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }

  // Prefixes the message with context ("reading 1.json: " + message). No-op when OK.
  Status WithContext(const std::string& context) const {
    return ok_ ? *this : Error(context + ": " + message_);
  }

 private:
  Status(std::string message, bool ok) : message_(std::move(message)), ok_(ok) {}
  std::string message_;
  bool ok_ = true;
};

template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT: implicit by design
    GB_CHECK_MSG(!status_.ok(), "StatusOr built from an OK status without a value");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }

  T& value() & {
    GB_CHECK_MSG(ok(), status_.message());
    return *value_;
  }
  const T& value() const& {
    GB_CHECK_MSG(ok(), status_.message());
    return *value_;
  }
  T&& value() && {
    GB_CHECK_MSG(ok(), status_.message());
    return std::move(*value_);
  }
  // The same with the error's message prefixed by `context` (see Status::WithContext).
  StatusOr<T> WithContext(const std::string& context) && {
    if (ok()) return std::move(*this);
    return status_.WithContext(context);
  }

  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace gazebank

// Returns early from the enclosing function when `expr` (a Status) is an error.
#define GB_RETURN_IF_ERROR(expr)             \
  do {                                       \
    ::gazebank::Status gb_status_ = (expr);  \
    if (!gb_status_.ok()) return gb_status_; \
  } while (false)

// `GB_ASSIGN_OR_RETURN(auto x, Make());` evaluates `Make()` (a StatusOr<T>); on error returns its
// Status from the enclosing function, else declares (or assigns) `x` with the moved-out value.
// It expands to two statements, so it cannot be the body of an unbraced if/for.
#define GB_ASSIGN_OR_RETURN(lhs, expr) \
  GB_ASSIGN_OR_RETURN_IMPL_(GB_STATUS_CONCAT_(gb_statusor_, __LINE__), lhs, expr)
#define GB_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                              \
  if (!tmp.ok()) return tmp.status();             \
  lhs = std::move(tmp).value()
#define GB_STATUS_CONCAT_(a, b) GB_STATUS_CONCAT_IMPL_(a, b)
#define GB_STATUS_CONCAT_IMPL_(a, b) a##b
