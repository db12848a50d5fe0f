// SPDX-License-Identifier: MIT
#include "tracker/search/index_key.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "core/file_io.h"

namespace gazebank::tracker {
namespace fs = std::filesystem;

StatusOr<fs::path> IndexKeyPath() {
  if (const char* f = std::getenv("GAZEBANK_INDEX_KEY_FILE"); f && *f) return fs::path(f);
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x && fs::path(x).is_absolute())
    return fs::path(x) / "gazebank" / "index.key";
  if (const char* h = std::getenv("HOME"); h && *h)
    return fs::path(h) / ".config" / "gazebank" / "index.key";
  return Status::Error(
      "no place for the index signing key: set HOME, XDG_CONFIG_HOME or GAZEBANK_INDEX_KEY_FILE");
}

namespace {

StatusOr<std::string> ReadKey(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return Status::Error(fmt::format("{}: {}", path.string(), std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) return Status::Error(path.string() + ": not a regular file");
  if ((st.st_mode & 077) != 0)
    return Status::Error(fmt::format(
        "{}: the index signing key may be read by others (mode {:o}); chmod 600 it, or delete "
        "it to make a new one (saved indexes are then rebuilt)",
        path.string(), st.st_mode & 0777));
  GB_ASSIGN_OR_RETURN(std::string key, ReadFile(path));
  if (key.size() != kIndexKeyBytes)
    return Status::Error(fmt::format("{}: an index signing key holds {} bytes, not {}",
                                     path.string(), kIndexKeyBytes, key.size()));
  return key;
}

// Writes a new random key beside `path` and links it into place, so that two processes creating
// it at once end with the same key (the loser of link() reads the winner's).
Status CreateKey(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  std::string key(kIndexKeyBytes, '\0');
  {
    std::ifstream urandom("/dev/urandom", std::ios::binary);
    if (!urandom.read(key.data(), static_cast<std::streamsize>(key.size())))
      return Status::Error("cannot read /dev/urandom for a new index signing key");
  }
  const std::string tmp = fmt::format("{}.tmp.{}", path.string(), ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return Status::Error(fmt::format("cannot create {}: {}", tmp, std::strerror(errno)));
  const bool written =
      ::write(fd, key.data(), key.size()) == static_cast<ssize_t>(key.size()) && ::fsync(fd) == 0;
  ::close(fd);
  const int linked = written ? ::link(tmp.c_str(), path.c_str()) : -1;
  const int link_errno = errno;
  ::unlink(tmp.c_str());
  if (!written) return Status::Error(fmt::format("cannot write {}", tmp));
  if (linked != 0 && link_errno != EEXIST)
    return Status::Error(
        fmt::format("cannot create {}: {}", path.string(), std::strerror(link_errno)));
  return Status::Ok();
}

}  // namespace

StatusOr<std::string> IndexSigningKey() {
  GB_ASSIGN_OR_RETURN(const fs::path path, IndexKeyPath());
  std::error_code ec;
  if (!fs::exists(path, ec)) GB_RETURN_IF_ERROR(CreateKey(path));
  return ReadKey(path).WithContext("the index signing key");
}

std::string IndexMac(std::string_view key, std::string_view header, std::string_view payload) {
  std::string mac(EVP_MAX_MD_SIZE, '\0');
  size_t len = 0;
  EVP_MAC* hmac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  EVP_MAC_CTX* ctx = hmac ? EVP_MAC_CTX_new(hmac) : nullptr;
  char digest[] = "SHA256";
  const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string("digest", digest, 0),
                               OSSL_PARAM_construct_end()};
  // The header's length first, so that no byte can move between header and payload unnoticed.
  const uint64_t header_length = header.size();
  const bool ok =
      ctx &&
      EVP_MAC_init(ctx, reinterpret_cast<const unsigned char*>(key.data()), key.size(), params) &&
      EVP_MAC_update(ctx, reinterpret_cast<const unsigned char*>(&header_length),
                     sizeof header_length) &&
      EVP_MAC_update(ctx, reinterpret_cast<const unsigned char*>(header.data()), header.size()) &&
      EVP_MAC_update(ctx, reinterpret_cast<const unsigned char*>(payload.data()), payload.size()) &&
      EVP_MAC_final(ctx, reinterpret_cast<unsigned char*>(mac.data()), &len, mac.size());
  EVP_MAC_CTX_free(ctx);
  EVP_MAC_free(hmac);
  if (!ok || len != kIndexMacBytes) return {};  // an empty MAC never matches a stored one
  mac.resize(len);
  return mac;
}

}  // namespace gazebank::tracker
