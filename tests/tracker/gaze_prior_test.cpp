// SPDX-License-Identifier: MIT
// Groups of real-eye images for the prior check (tracker/studies/gaze_prior.h, issue 30).
#include "tracker/studies/gaze_prior.h"

#include "tracker/sources/dataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace gazebank::tracker {
namespace {

TEST(GazePrior, RangesGroupNumericStems) {
  auto g = ParseImageGroups("0-1499,1500-2999");
  ASSERT_TRUE(g.ok()) << g.message();
  EXPECT_EQ(g->Names(), (std::vector<std::string>{"0-1499", "1500-2999"}));
  EXPECT_EQ(g->Of("dir/0042.jpg"), std::vector<std::string>{"0-1499"});
  EXPECT_EQ(g->Of("1500.png"), std::vector<std::string>{"1500-2999"});
  EXPECT_TRUE(g->Of("3000.jpg").empty());
  EXPECT_TRUE(g->Of("eye_12.jpg").empty());  // not a number
  // Overlapping ranges: an image counts in each.
  auto both = ParseImageGroups("0-10,5-20");
  ASSERT_TRUE(both.ok());
  EXPECT_EQ(both->Of("7.jpg").size(), 2u);
}

TEST(GazePrior, NumericStemsAreWholeNumbersOnly) {
  EXPECT_EQ(NumericStem("dir/0042.jpg"), 42u);
  EXPECT_EQ(NumericStem("7"), 7u);
  EXPECT_FALSE(NumericStem("x1.jpg"));
  EXPECT_FALSE(NumericStem("-3.jpg"));
  EXPECT_FALSE(NumericStem("12a.png"));
  EXPECT_FALSE(NumericStem(".jpg"));                         // a dot file: its stem is ".jpg"
  EXPECT_FALSE(NumericStem("99999999999999999999999.jpg"));  // past 64 bits
}

TEST(GazePrior, BadRangesAreRefusedWithWhatIsWrong) {
  for (const char* bad : {"", "5-2", "x-3", "12", "1-2,,3-4", "-5"}) {
    auto g = ParseImageGroups(bad);
    EXPECT_FALSE(g.ok()) << bad;
  }
  auto missing = ParseImageGroups("@/nonexistent/groups.txt");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("groups.txt"), std::string::npos) << missing.message();
}

TEST(GazePrior, AListFileNamesEachStemsGroup) {
  const auto path = std::filesystem::temp_directory_path() / "gazebank_gaze_prior_groups.txt";
  {
    std::ofstream out(path);
    out << "# participant, eye\n0001 p00-right\n\n1501 p00-left\n0002 p00-right\n";
  }
  auto g = ParseImageGroups("@" + path.string());
  ASSERT_TRUE(g.ok()) << g.message();
  EXPECT_EQ(g->Names(), (std::vector<std::string>{"p00-left", "p00-right"}));
  EXPECT_EQ(g->Of("x/0002.jpg"), std::vector<std::string>{"p00-right"});
  EXPECT_TRUE(g->Of("0003.jpg").empty());
  {
    std::ofstream out(path);
    out << "0001\n";  // no group
  }
  EXPECT_FALSE(ParseImageGroups("@" + path.string()).ok());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace gazebank::tracker
