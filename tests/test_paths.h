// SPDX-License-Identifier: MIT
// Where tests find data that lives beside the project (never committed into it).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "core/bank.h"

namespace gazebank::testing {

// The shared folder (../shared by default, GAZEBANK_SHARED overrides).
inline std::filesystem::path SharedDir() {
  if (const char* env = std::getenv("GAZEBANK_SHARED")) return env;
#ifdef GB_TEST_SHARED_DIR
  return GB_TEST_SHARED_DIR;
#else
  return "../shared";
#endif
}

inline std::filesystem::path SourceDir() {
  if (const char* env = std::getenv("GAZEBANK_SOURCE_DIR")) return env;
#ifdef GB_TEST_SOURCE_DIR
  return GB_TEST_SOURCE_DIR;
#else
  return ".";
#endif
}

// The replay recordings (scripts/fetch-recordings puts them in .cache/recordings).
inline std::filesystem::path RecordingsDir() {
  if (const char* env = std::getenv("GAZEBANK_RECORDINGS")) return env;
  return SourceDir() / ".cache" / "recordings";
}

// Whether the UnityEyes pack is beside the project and not hidden (GAZEBANK_HIDE_UNITYEYES=1 hides
// it, to run the suite as a user without it would).
inline bool UnityEyesAvailable() {
  const char* hide = std::getenv("GAZEBANK_HIDE_UNITYEYES");
  if (hide && *hide && std::string(hide) != "0") return false;
  return std::filesystem::exists(SharedDir() / "unityeyes" / "ShapePCA" / "mesh_mean.txt");
}

// The pack the default run uses, as tests name it: "unityeyes" or "builtin".
inline std::string DefaultPackName() { return UnityEyesAvailable() ? "unityeyes" : "builtin"; }

// The bank the CTest fixture `fixture.test_bank` renders (3000 samples, paper crop, fast, the
// webcam scene) with the default pack: <stem>_unityeyes.bank or <stem>_builtin.bank.
inline std::filesystem::path TestBankPath() {
  if (const char* env = std::getenv("GAZEBANK_TEST_BANK")) return env;
#ifdef GB_TEST_BANK_PATH
  const std::string stem = GB_TEST_BANK_PATH;
#else
  const std::string stem = "test_cache/webcam_fast_3000";
#endif
  return stem + "_" + DefaultPackName() + ".bank";
}

// The test bank as the tracker matches it: with the descriptor its metadata names.
inline StatusOr<std::unique_ptr<Bank>> OpenTestBank() {
  GB_ASSIGN_OR_RETURN(auto bank, Bank::Open(TestBankPath()));
  return bank->WithOwnDescriptor();
}

}  // namespace gazebank::testing

#define GB_REQUIRE_TEST_BANK()                                                              \
  do {                                                                                      \
    if (!std::filesystem::exists(::gazebank::testing::TestBankPath()))                      \
      GTEST_SKIP() << "needs the test bank (rendered by the fixture.test_bank CTest test)"; \
  } while (false)

#define GB_REQUIRE_RECORDING(name)                                               \
  do {                                                                           \
    if (!std::filesystem::exists(::gazebank::testing::RecordingsDir() / (name))) \
      GTEST_SKIP() << "needs the replay recording " << (name)                    \
                   << " (run scripts/fetch-recordings; scripts/test does it)";   \
  } while (false)

// Skips (visibly: ctest reports it as skipped) when a shared file is missing.
#define GB_REQUIRE_SHARED_FILE(path)                                                \
  do {                                                                              \
    if (!std::filesystem::exists(path))                                             \
      GTEST_SKIP() << "needs " << (path).string()                                   \
                   << " (the shared data beside the project; set GAZEBANK_SHARED)"; \
  } while (false)
