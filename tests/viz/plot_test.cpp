#include <gtest/gtest.h>

#include <vector>

#include "viz/plot_png.hpp"

namespace agv::viz {
namespace {

TEST(AxisTicks, RoundStepsNearFiveTicksWithinTheRange) {
  // A success axis padded by 5 %, minutes of training, a reward axis.
  EXPECT_EQ(axis_ticks(-4.875, 102.4), (std::vector<double>{0, 20, 40, 60, 80, 100}));
  EXPECT_EQ(axis_ticks(0.0, 4.98), (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_EQ(axis_ticks(-260.0, 130.0), (std::vector<double>{-200, -100, 0, 100}));
  const std::vector<double> fine = axis_ticks(0.3, 0.4);  // ends on ticks, whatever 0.3 / 0.02 rounds to
  ASSERT_EQ(fine.size(), 6u);
  EXPECT_NEAR(fine.front(), 0.3, 1e-12);
  EXPECT_NEAR(fine.back(), 0.4, 1e-12);
  EXPECT_TRUE(axis_ticks(1.0, 1.0).empty());
  EXPECT_TRUE(axis_ticks(0.0, 1.0 / 0.0).empty());
}

TEST(PlotLines, DrawsEverySeriesOnTheCanvas) {
  const Series rising{"rising", {0, 1, 2, 3}, {0, 10, 20, 30}, {255, 0, 0}, 2};
  const cv::Mat img = plot_lines({rising}, {"title", "x", "y", 640, 360});
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 360);
  int blue = 0;  // the series' colour (BGR) appears where the line is drawn
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) blue += img.at<cv::Vec3b>(r, c) == cv::Vec3b(255, 0, 0);
  EXPECT_GT(blue, 300);
}

}  // namespace
}  // namespace agv::viz
