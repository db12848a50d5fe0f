// SPDX-License-Identifier: MIT
#include "core/file_io.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace gazebank {
namespace {
namespace fs = std::filesystem;

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("gazebank_file_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FileIoTest, AtomicWriteReplacesAndLeavesNoTemp) {
  const fs::path p = dir_ / "a.json";
  ASSERT_TRUE(WriteFileAtomic(p, "first").ok());
  ASSERT_TRUE(WriteFileAtomic(p, "second").ok());
  EXPECT_EQ(ReadFile(p).value(), "second");
  EXPECT_FALSE(fs::exists(TempPathFor(p)));
}

TEST_F(FileIoTest, FailedWriteKeepsTheOldFile) {
  const fs::path p = dir_ / "keep.txt";
  ASSERT_TRUE(WriteFileAtomic(p, "precious").ok());
  // A directory where the temp file must go makes the write fail before anything is replaced.
  fs::create_directories(TempPathFor(p));
  EXPECT_FALSE(WriteFileAtomic(p, "new").ok());
  EXPECT_EQ(ReadFile(p).value(), "precious");
}

TEST_F(FileIoTest, ErrorsNameThePath) {
  auto r = ReadFile(dir_ / "missing.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("missing.txt"), std::string::npos);
  EXPECT_FALSE(ReadFile(dir_).ok());
  EXPECT_FALSE(WriteFileAtomic(dir_ / "no" / "such" / "dir.txt", "x").ok());
}

TEST_F(FileIoTest, EnsureDirectoryRefusesAFile) {
  ASSERT_TRUE(EnsureDirectory(dir_ / "x" / "y").ok());
  EXPECT_TRUE(fs::is_directory(dir_ / "x" / "y"));
  ASSERT_TRUE(WriteFileAtomic(dir_ / "file", "x").ok());
  auto s = EnsureDirectory(dir_ / "file");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("not a directory"), std::string::npos);
}

// Images are read whole or refused: OpenCV alone decodes a half JPEG as a whole image, its lost
// rows filled with grey.
TEST_F(FileIoTest, TruncatedImagesAreRefusedWholeOnesRead) {
  cv::Mat img(40, 60, CV_8UC3);
  cv::randu(img, 0, 255);
  for (const char* ext : {".jpg", ".png"}) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(ext, img, bytes));
    const std::string whole(bytes.begin(), bytes.end());
    ASSERT_TRUE(WriteFileAtomic(dir_ / (std::string("whole") + ext), whole).ok());
    auto good = ReadImageFile(dir_ / (std::string("whole") + ext), cv::IMREAD_COLOR);
    ASSERT_TRUE(good.ok()) << good.message();
    EXPECT_EQ(good->size(), img.size());
    const std::string half = whole.substr(0, whole.size() / 2);
    EXPECT_NE(ImageTruncation(half), "") << ext;
    ASSERT_TRUE(WriteFileAtomic(dir_ / (std::string("half") + ext), half).ok());
    auto bad = ReadImageFile(dir_ / (std::string("half") + ext), cv::IMREAD_COLOR);
    ASSERT_FALSE(bad.ok()) << ext;
    EXPECT_NE(bad.message().find("truncated"), std::string::npos) << bad.message();
  }
  ASSERT_TRUE(WriteFileAtomic(dir_ / "text.jpg", "not an image").ok());
  EXPECT_FALSE(ReadImageFile(dir_ / "text.jpg", cv::IMREAD_COLOR).ok());
  EXPECT_FALSE(ReadImageFile(dir_ / "missing.png", cv::IMREAD_COLOR).ok());
}

}  // namespace
}  // namespace gazebank
