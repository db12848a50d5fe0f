// SPDX-License-Identifier: MIT
// The UnityEyes pack beside the project, loaded once per test binary; nullptr when absent (tests
// then skip, visibly).
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "synth/model_pack.h"
#include "tests/test_paths.h"

namespace gazebank::synth::testing_support {

inline const EyeModelPack* SharedPack() {
  static const std::unique_ptr<EyeModelPack> pack = []() -> std::unique_ptr<EyeModelPack> {
    auto dir = FindUnityEyesPack((gazebank::testing::SharedDir() / "unityeyes").string());
    if (!dir.ok()) return nullptr;
    auto p = LoadUnityEyesPack(*dir);
    EXPECT_TRUE(p.ok()) << p.message();
    return p.ok() ? std::make_unique<EyeModelPack>(std::move(*p)) : nullptr;
  }();
  return pack.get();
}

}  // namespace gazebank::synth::testing_support

#define GB_REQUIRE_SHARED_PACK()                                                               \
  do {                                                                                         \
    if (!::gazebank::synth::testing_support::SharedPack())                                     \
      GTEST_SKIP() << "needs the UnityEyes asset pack (../shared/unityeyes, GAZEBANK_SHARED)"; \
  } while (false)
