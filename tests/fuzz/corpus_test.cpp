// SPDX-License-Identifier: MIT
// Every seed and regression input of tests/fuzz/corpus/ through its fuzz target's own body, in the
// normal build (and, in build-sanitize/, under ASan+UBSan): an input that once crashed a reader,
// or broke the invariants a target checks, fails here without clang or libFuzzer. The targets'
// sources are compiled in, each with its entry point renamed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#define LLVMFuzzerTestOneInput FuzzBankOneInput
#include "tests/fuzz/fuzz_bank.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput FuzzSampleJsonOneInput
#include "tests/fuzz/fuzz_sample_json.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput FuzzValuesOneInput
#include "tests/fuzz/fuzz_values.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput Fuzz3dsOneInput
#include "tests/fuzz/fuzz_3ds.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput FuzzModelPackOneInput
#include "tests/fuzz/fuzz_model_pack.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput FuzzSavedIndexOneInput
#include "tests/fuzz/fuzz_saved_index.cpp"
#undef LLVMFuzzerTestOneInput

namespace {
namespace fs = std::filesystem;
using Target = int (*)(const uint8_t*, size_t);

struct Corpus {
  const char* folder;
  Target target;
};

class CorpusReplay : public ::testing::TestWithParam<Corpus> {};

TEST_P(CorpusReplay, EveryInputIsHandled) {
  // fuzz_model_pack starts from the built-in pack this build generates.
  setenv("GAZEBANK_FUZZ_PACK", GB_TEST_BUILTIN_PACK_DIR, 0);
  const fs::path dir = fs::path(GB_TEST_SOURCE_DIR) / "tests/fuzz/corpus" / GetParam().folder;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  ASSERT_FALSE(files.empty()) << "no seeds in " << dir;
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    std::ifstream in(f, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    // A target aborts on a broken invariant, and a crash kills this test: either fails it.
    EXPECT_EQ(GetParam().target(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

// The saved-index seeds are signed with the harness's key for its bank: all four must load, or
// the fuzzer would never get past the signature (regenerate them as fuzz_saved_index.cpp says).
TEST(CorpusSeeds, EverySavedIndexSeedLoads) {
  const fs::path dir = fs::path(GB_TEST_SOURCE_DIR) / "tests/fuzz/corpus/saved_index";
  int seeds = 0;
  saved_index_loads = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".index") continue;
    ++seeds;
    std::ifstream in(e.path(), std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    FuzzSavedIndexOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  EXPECT_EQ(seeds, 4);
  EXPECT_EQ(saved_index_loads, seeds);
}

INSTANTIATE_TEST_SUITE_P(Targets, CorpusReplay,
                         ::testing::Values(Corpus{"bank", FuzzBankOneInput},
                                           Corpus{"sample_json", FuzzSampleJsonOneInput},
                                           Corpus{"values", FuzzValuesOneInput},
                                           Corpus{"3ds", Fuzz3dsOneInput},
                                           Corpus{"model_pack", FuzzModelPackOneInput},
                                           Corpus{"saved_index", FuzzSavedIndexOneInput}),
                         [](const ::testing::TestParamInfo<Corpus>& p) {
                           return std::string(p.param.folder);
                         });

}  // namespace
