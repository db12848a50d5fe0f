// SPDX-License-Identifier: MIT
// The eye model packs tests use, each loaded once per test binary:
//   SharedPack():  the UnityEyes pack beside the project; nullptr when absent or hidden
//                  (GAZEBANK_HIDE_UNITYEYES=1), and the tests that need it skip, visibly;
//   BuiltinPack(): the pack the build generates (build/packs/builtin);
//   TestPack():    what a user gets by default: the UnityEyes pack when present, else the
//                  built-in one. Tests of behaviour every pack must have use this, so the suite
//                  run with the UnityEyes pack hidden exercises the built-in pack.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "synth/model_pack.h"
#include "tests/test_paths.h"

namespace gazebank::synth::testing_support {

inline const EyeModelPack* SharedPack() {
  static const std::unique_ptr<EyeModelPack> pack = []() -> std::unique_ptr<EyeModelPack> {
    if (UnityEyesHidden()) return nullptr;
    auto dir = FindUnityEyesPack((gazebank::testing::SharedDir() / "unityeyes").string());
    if (!dir.ok()) return nullptr;
    auto p = LoadEyeModelPack(*dir);
    EXPECT_TRUE(p.ok()) << p.message();
    return p.ok() ? std::make_unique<EyeModelPack>(std::move(*p)) : nullptr;
  }();
  return pack.get();
}

inline const EyeModelPack* BuiltinPack() {
  static const std::unique_ptr<EyeModelPack> pack = []() -> std::unique_ptr<EyeModelPack> {
    auto p = LoadEyeModelPack(BuiltinPackDir());
    EXPECT_TRUE(p.ok()) << p.message();
    return p.ok() ? std::make_unique<EyeModelPack>(std::move(*p)) : nullptr;
  }();
  return pack.get();
}

inline const EyeModelPack* TestPack() { return SharedPack() ? SharedPack() : BuiltinPack(); }

// The --assets value that selects TestPack() in a job.
inline std::string TestPackAssets() { return TestPack() ? TestPack()->root.string() : "builtin"; }

}  // namespace gazebank::synth::testing_support

#define GB_REQUIRE_SHARED_PACK()                                                               \
  do {                                                                                         \
    if (!::gazebank::synth::testing_support::SharedPack())                                     \
      GTEST_SKIP() << "needs the UnityEyes asset pack (../shared/unityeyes, GAZEBANK_SHARED)"; \
  } while (false)

#define GB_REQUIRE_TEST_PACK()                                                             \
  do {                                                                                     \
    if (!::gazebank::synth::testing_support::TestPack())                                   \
      GTEST_SKIP() << "needs an eye model pack (the build generates build/packs/builtin)"; \
  } while (false)

namespace gazebank::synth::testing_support {

// A fixture over TestPack(), skipped (visibly) when there is none.
class PackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    GB_REQUIRE_TEST_PACK();
    pack_ = TestPack();
  }
  const EyeModelPack* pack_ = nullptr;
};

}  // namespace gazebank::synth::testing_support
