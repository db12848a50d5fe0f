// SPDX-License-Identifier: MIT
#include "core/status.h"

#include <gtest/gtest.h>

namespace gazebank {
namespace {

StatusOr<int> Half(int x) {
  if (x % 2) return Status::Error("odd");
  return x / 2;
}

Status Chain(int x) {
  GB_RETURN_IF_ERROR(Half(x).status());
  return Status::Ok();
}

TEST(StatusTest, ValueOrError) {
  EXPECT_EQ(Half(4).value(), 2);
  EXPECT_FALSE(Half(3).ok());
  EXPECT_EQ(Half(3).message(), "odd");
  EXPECT_EQ(Status::Error("x").WithContext("file.json").message(), "file.json: x");
  EXPECT_TRUE(Status::Ok().WithContext("ignored").ok());
  EXPECT_FALSE(Chain(3).ok());
  EXPECT_TRUE(Chain(2).ok());
}

TEST(StatusDeathTest, ValueOfAnErrorAborts) { EXPECT_DEATH((void)Half(3).value(), "odd"); }

}  // namespace
}  // namespace gazebank
