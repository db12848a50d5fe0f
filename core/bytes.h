// SPDX-License-Identifier: MIT
// Plain values appended to and read back from a byte string (little-endian on the machines this
// builds for), for the small binary files that are not banks (saved indexes).
#pragma once

#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace gazebank {

template <typename T>
void AppendBytes(std::string* out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out->append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Reads a T at *offset and advances it; false (and *offset unchanged) when too few bytes remain.
template <typename T>
bool TakeBytes(std::string_view in, size_t* offset, T* v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (*offset > in.size() || in.size() - *offset < sizeof(T)) return false;
  std::memcpy(v, in.data() + *offset, sizeof(T));
  *offset += sizeof(T);
  return true;
}

}  // namespace gazebank
