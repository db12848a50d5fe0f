// SPDX-License-Identifier: MIT
// The build's version: the project version, and `git describe` of the source tree it was built
// from when that was a git checkout ("0.1.0+git.7d1762c", "-dirty" with uncommitted changes).
// Printed by every tool's --version and written into what they make (bank metadata, sample JSON),
// so a result can be traced to the build that made it.
#pragma once

#include <string>

namespace gazebank {

const std::string& GazebankVersion();

}  // namespace gazebank
