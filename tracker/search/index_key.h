// SPDX-License-Identifier: MIT
// The secret that signs saved indexes. FAISS's and FLANN's deserialisers trust the structure of
// what they read (fuzzing a FAISS HNSW index found an out-of-bounds read in its first seconds),
// and the payload hash of a saved index only catches accidental corruption: anyone can recompute
// it. So a saved index also carries an HMAC-SHA256 of its header and payload under a key that
// only this user holds, and the loader hands the backends only bytes whose signature matches:
// indexes written by this user's gazebank (on any machine that shares the key file).
//
// The key: the file named by GAZEBANK_INDEX_KEY_FILE, else $XDG_CONFIG_HOME/gazebank/index.key
// (an absolute XDG_CONFIG_HOME only), else $HOME/.config/gazebank/index.key; 32 random bytes,
// created with mode 0600 on first use (concurrent first uses agree on one key).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "core/status.h"

namespace gazebank::tracker {

inline constexpr size_t kIndexKeyBytes = 32;
inline constexpr size_t kIndexMacBytes = 32;  // HMAC-SHA256

// Where the key lives (see above); an error when neither variable gives a usable folder.
StatusOr<std::filesystem::path> IndexKeyPath();
// The key, read from IndexKeyPath(), created there when missing; a file of another size, or one
// that others may read, is refused.
StatusOr<std::string> IndexSigningKey();
// HMAC-SHA256 under `key` of the header's length (u64), `header`, then `payload`
// (kIndexMacBytes bytes; empty if OpenSSL fails, which matches no stored signature).
std::string IndexMac(std::string_view key, std::string_view header, std::string_view payload);

}  // namespace gazebank::tracker
