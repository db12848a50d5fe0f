// SPDX-License-Identifier: MIT
// Invariant checks for programmer errors. They stay on in release builds: a violated invariant
// aborts with the failed expression, both values and the source location. Runtime failures a user
// can act on (missing file, bad JSON, no EGL) are *not* checked this way; they come back as a
// Status (core/status.h) and are reported once, at the edge.
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>

namespace gazebank::internal {

[[noreturn]] void CheckFailed(const char* file, int line, const std::string& message);

template <typename A, typename B>
std::string FormatCheckOp(const char* expr, const A& a, const B& b) {
  std::ostringstream os;
  os << expr << " (" << a << " vs. " << b << ")";
  return os.str();
}

}  // namespace gazebank::internal

#define GB_CHECK(cond)                                                         \
  do {                                                                         \
    if (!(cond)) ::gazebank::internal::CheckFailed(__FILE__, __LINE__, #cond); \
  } while (false)

#define GB_CHECK_MSG(cond, msg)                                                                 \
  do {                                                                                          \
    if (!(cond))                                                                                \
      ::gazebank::internal::CheckFailed(__FILE__, __LINE__, std::string(#cond) + ": " + (msg)); \
  } while (false)

#define GB_CHECK_OP(op, a, b)                                                              \
  do {                                                                                     \
    const auto& gb_check_a = (a);                                                          \
    const auto& gb_check_b = (b);                                                          \
    if (!(gb_check_a op gb_check_b))                                                       \
      ::gazebank::internal::CheckFailed(                                                   \
          __FILE__, __LINE__,                                                              \
          ::gazebank::internal::FormatCheckOp(#a " " #op " " #b, gb_check_a, gb_check_b)); \
  } while (false)

#define GB_CHECK_EQ(a, b) GB_CHECK_OP(==, a, b)
#define GB_CHECK_NE(a, b) GB_CHECK_OP(!=, a, b)
#define GB_CHECK_LT(a, b) GB_CHECK_OP(<, a, b)
#define GB_CHECK_LE(a, b) GB_CHECK_OP(<=, a, b)
#define GB_CHECK_GT(a, b) GB_CHECK_OP(>, a, b)
#define GB_CHECK_GE(a, b) GB_CHECK_OP(>=, a, b)
