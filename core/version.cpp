// SPDX-License-Identifier: MIT
#include "core/version.h"

#include "gazebank_version.h"

namespace gazebank {

const std::string& GazebankVersion() {
  static const std::string version = GAZEBANK_VERSION_STRING;
  return version;
}

}  // namespace gazebank
