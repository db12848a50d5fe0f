// SPDX-License-Identifier: MIT
// libFuzzer target: the CLI's value parsers and the small JSON readers they share: the input's
// first byte picks the parser, the rest is its text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/descriptor.h"
#include "core/eye_crop.h"
#include "core/geometry.h"
#include "core/index_set.h"
#include "core/json_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  using namespace gazebank;
  switch (data[0] % 6) {
    case 0: {
      IndexSet set;
      (void)ParseShard(text, &set);
      break;
    }
    case 1:
      (void)ParseUnsigned(text, UINT64_MAX);
      break;
    case 2:
      if (auto c = CropGeometry::Parse(text); c.ok()) (void)c->ToString();
      break;
    case 3:
      (void)ParseImageSize(text);
      break;
    case 4:
      if (auto d = DescriptorSpec::Parse(text); d.ok()) (void)d->ToString();
      break;
    default:
      if (auto j = ParseJsonLimited(text, "fuzz"); j.ok()) {
        (void)IndexSet::FromJson(*j);
        (void)j->dump();
      }
  }
  return 0;
}
