// The line plots behind the benchmark figures: resampling, ticks, rendering.
#include <fhdrl/core/error.hpp>
#include <fhdrl/viz/plots.hpp>

#include <gtest/gtest.h>

#include <vector>



namespace fhdrl {
namespace {


TEST(Plots, ResampleTicksAndRender) {
  const std::vector<double> x{0, 2, 4}, y{0, 10, 30};
  const auto r = resample_series(x, y, {-1, 0, 1, 3, 4, 10});
  EXPECT_EQ(r, (std::vector<double>{0, 0, 5, 20, 30, 30}));
  EXPECT_EQ(nice_ticks(0, 100, 5), (std::vector<double>{0, 20, 40, 60, 80, 100}));
  EXPECT_EQ(nice_ticks(0, 7, 6), (std::vector<double>{0, 2, 4, 6}));
  LinePlot plot;
  plot.title = "t";
  plot.series.push_back({"a", x, y, {0, 5, 20}, {0, 15, 40}});
  const cv::Mat img = render_line_plot(plot);
  EXPECT_EQ(img.cols, plot.width_px);
  EXPECT_EQ(img.rows, plot.height_px);
  plot.series.push_back({"bad", x, {1, 2}, {}, {}});
  EXPECT_THROW(render_line_plot(plot), ParameterError);
  EXPECT_NE(series_color(0), series_color(1));
}

}  // namespace
}  // namespace fhdrl
