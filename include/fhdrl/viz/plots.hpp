#pragma once
/// Line plots with shaded spreads and per-method path panels, drawn with OpenCV (no Python), for
/// the benchmark's figures.
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace fhdrl {

/// One curve: y_mean over x, with a band from y_low to y_high (skipped when both are empty).
struct PlotSeries {
  std::string label;
  std::vector<double> x;       ///< ascending, data units
  std::vector<double> y_mean;  ///< same length as x
  std::vector<double> y_low;   ///< same length as x, or empty
  std::vector<double> y_high;  ///< same length as x, or empty
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  bool legend_bottom_right = false;  ///< default upper left, where growing curves start low
  int width_px = 960;
  int height_px = 620;
};

/// BGR image of the plot with axes, ticks, labels and a legend. Axis ranges cover every series
/// (y from 0). Throws ParameterError when a series' vectors disagree in length.
cv::Mat render_line_plot(const LinePlot& plot);

/// About `target` evenly spaced round tick values (1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// Linear interpolation of the polyline (x, y) at each grid value; before x.front() it gives
/// y.front(), after x.back() it holds y.back() (a finished trial keeps its final value). x must be
/// non-decreasing and of y's length; empty input gives zeros.
std::vector<double> resample_series(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& grid);

/// The distinct BGR colour of series `index` (cycles after ten).
cv::Scalar series_color(int index);

/// One panel of a path figure: a title and paths (map frame, metres); the first path is drawn
/// strong, the others faint.
struct PathPanel {
  std::string title;
  std::vector<Path> paths;
};

/// The panels side by side (up to `columns` per row), each the map with its paths, with a key
/// (start and end dots) along the bottom.
cv::Mat render_path_panels(const OccupancyGrid& map, const std::vector<PathPanel>& panels, int columns = 3);

}  // namespace fhdrl
