#include "camera/tag_family.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace vfg::cam {
namespace {

TEST(TagFamily, PatternHasWhiteQuietZoneAndBlackBorder) {
  const cv::Mat p = TagPattern36h11(0);
  ASSERT_EQ(p.rows, 10);
  ASSERT_EQ(p.cols, 10);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(p.at<uchar>(0, i), 255);
    EXPECT_EQ(p.at<uchar>(9, i), 255);
    EXPECT_EQ(p.at<uchar>(i, 0), 255);
    EXPECT_EQ(p.at<uchar>(i, 9), 255);
  }
  for (int i = 1; i < 9; ++i) {
    EXPECT_EQ(p.at<uchar>(1, i), 0);
    EXPECT_EQ(p.at<uchar>(8, i), 0);
    EXPECT_EQ(p.at<uchar>(i, 1), 0);
    EXPECT_EQ(p.at<uchar>(i, 8), 0);
  }
}

TEST(TagFamily, CodesDifferAndIdsAreChecked) {
  EXPECT_EQ(TagFamily36h11Size(), 587);
  EXPECT_EQ(TagBlackWidthCells(), 8);
  EXPECT_EQ(TagTotalWidthCells(), 10);
  const cv::Mat a = TagPattern36h11(0), b = TagPattern36h11(1);
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1), 0.0);
  EXPECT_THROW(TagPattern36h11(587), vfg::Error);
  EXPECT_THROW(TagPattern36h11(-1), vfg::Error);
}

}  // namespace
}  // namespace vfg::cam
