#include <fhdrl/core/error.hpp>
#include <fhdrl/viz/map_image.hpp>
#include <fhdrl/viz/plots.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fhdrl {
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kAxis(60, 60, 60);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, decimals), std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

void put_text(cv::Mat& img, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour,
              int thickness = 1) {
  cv::putText(img, text, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1.0;
  target = std::max(2, target);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + step * 1e-9; v += step) ticks.push_back(v);
  return ticks;
}

std::vector<double> resample_series(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& grid) {
  std::vector<double> out(grid.size(), 0.0);
  if (x.empty() || x.size() != y.size()) return out;
  std::size_t j = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double g = grid[i];
    if (g <= x.front()) {
      out[i] = y.front();
      continue;
    }
    if (g >= x.back()) {
      out[i] = y.back();
      continue;
    }
    while (j + 1 < x.size() && x[j + 1] < g) ++j;  // grid ascending: j only moves forward
    const double dx = x[j + 1] - x[j];
    const double t = dx > 0 ? (g - x[j]) / dx : 1.0;
    out[i] = y[j] + t * (y[j + 1] - y[j]);
  }
  return out;
}

cv::Scalar series_color(int index) {
  // Tableau-10 in BGR: distinct on white and for the common colour-vision deficiencies.
  static const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                                        {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127},
                                        {34, 189, 188}, {207, 190, 23}};
  return kColours[static_cast<std::size_t>(std::max(0, index)) % 10];
}

namespace {

// The data ranges of a plot (x from at most 0, y from 0, both out to their last tick) and the
// pixel rectangle they map onto.
struct PlotFrame {
  double x_lo = 0.0, x_hi = 1.0, y_hi = 1.0;
  std::vector<double> x_ticks, y_ticks;
  cv::Rect area;

  int px(double x) const { return area.x + static_cast<int>(std::lround((x - x_lo) / (x_hi - x_lo) * area.width)); }
  int py(double y) const { return area.y + area.height - static_cast<int>(std::lround(y / y_hi * area.height)); }
};

constexpr int kLeftMargin = 90, kRightMargin = 30, kTopMargin = 50, kBottomMargin = 70;

PlotFrame plot_frame(const LinePlot& plot) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_hi = 0.0;
  for (const PlotSeries& s : plot.series) {
    const auto n = s.x.size();
    if (s.y_mean.size() != n || (!s.y_low.empty() && s.y_low.size() != n) || (!s.y_high.empty() && s.y_high.size() != n))
      throw ParameterError("plot series '" + s.label + "'", "x, y_mean, y_low and y_high must have equal lengths");
    for (std::size_t i = 0; i < n; ++i) {
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_hi = std::max(y_hi, s.y_mean[i]);
      if (!s.y_high.empty()) y_hi = std::max(y_hi, s.y_high[i]);
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0.0, x_hi = 1.0;
  x_lo = std::min(x_lo, 0.0);
  if (!(x_hi > x_lo)) x_hi = x_lo + 1.0;
  if (!(y_hi > 0.0)) y_hi = 1.0;
  PlotFrame f;
  f.x_ticks = nice_ticks(x_lo, x_hi, 8);
  f.y_ticks = nice_ticks(0.0, y_hi * 1.02, 6);
  f.x_lo = x_lo;
  f.x_hi = std::max(x_hi, f.x_ticks.back());
  f.y_hi = std::max(y_hi, f.y_ticks.back());
  f.area = cv::Rect(kLeftMargin, kTopMargin, plot.width_px - kLeftMargin - kRightMargin,
                    plot.height_px - kTopMargin - kBottomMargin);
  return f;
}

// Grid lines, tick marks and tick labels on both axes.
void draw_ticks(cv::Mat& img, const PlotFrame& f) {
  const cv::Rect& area = f.area;
  const double x_step = f.x_ticks.size() > 1 ? f.x_ticks[1] - f.x_ticks[0] : 1.0;
  const double y_step = f.y_ticks.size() > 1 ? f.y_ticks[1] - f.y_ticks[0] : 1.0;
  for (const double v : f.x_ticks) {
    const int x = f.px(v);
    cv::line(img, {x, area.y}, {x, area.y + area.height}, kGrid, 1);
    cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + 6}, kAxis, 1);
    const std::string label = tick_label(v, x_step);
    put_text(img, label, {x - text_size(label, 0.5).width / 2, area.y + area.height + 24}, 0.5, kBlack);
  }
  for (const double v : f.y_ticks) {
    const int y = f.py(v);
    cv::line(img, {area.x, y}, {area.x + area.width, y}, kGrid, 1);
    cv::line(img, {area.x - 6, y}, {area.x, y}, kAxis, 1);
    const std::string label = tick_label(v, y_step);
    put_text(img, label, {area.x - 10 - text_size(label, 0.5).width, y + 5}, 0.5, kBlack);
  }
}

// Bands first, blended, so no curve hides under another method's spread; then the mean curves.
void draw_series(cv::Mat& img, const PlotFrame& f, const std::vector<PlotSeries>& series) {
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    if (s.y_low.empty() || s.y_high.empty() || s.x.size() < 2) continue;
    std::vector<cv::Point> poly;
    poly.reserve(2 * s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) poly.emplace_back(f.px(s.x[i]), f.py(s.y_high[i]));
    for (std::size_t i = s.x.size(); i-- > 0;) poly.emplace_back(f.px(s.x[i]), f.py(s.y_low[i]));
    cv::Mat layer = img.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, series_color(static_cast<int>(k)), cv::LINE_AA);
    cv::addWeighted(layer, 0.12, img, 0.88, 0.0, img);  // light: five overlapping bands stay readable
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    std::vector<cv::Point> line;
    line.reserve(s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) line.emplace_back(f.px(s.x[i]), f.py(s.y_mean[i]));
    if (line.size() >= 2) cv::polylines(img, line, false, series_color(static_cast<int>(k)), 2, cv::LINE_AA);
  }
}

// The title (shrunk until it fits rather than clipped), the x label and the vertical y label.
void draw_labels(cv::Mat& img, const PlotFrame& f, const LinePlot& plot) {
  const cv::Rect& area = f.area;
  double title_scale = 0.7;
  while (title_scale > 0.35 && text_size(plot.title, title_scale, 2).width > plot.width_px - kLeftMargin / 2 - 10)
    title_scale -= 0.05;
  put_text(img, plot.title, {kLeftMargin / 2, 32}, title_scale, kBlack, 2);
  put_text(img, plot.x_label, {area.x + area.width / 2 - text_size(plot.x_label, 0.6).width / 2, plot.height_px - 20}, 0.6,
           kBlack);
  // Vertical y label: draw horizontally, rotate 90 degrees, paste at the left edge.
  const cv::Size ts = text_size(plot.y_label, 0.6);
  cv::Mat label(ts.height + 10, ts.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  put_text(label, plot.y_label, {2, ts.height + 3}, 0.6, kBlack);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y0 = std::max(0, area.y + area.height / 2 - label.rows / 2);
  if (label.cols + 8 <= img.cols && y0 + label.rows <= img.rows) label.copyTo(img(cv::Rect(8, y0, label.cols, label.rows)));
}

// A boxed key of the series' colours and labels, upper left or bottom right of the plot area.
void draw_legend(cv::Mat& img, const PlotFrame& f, const LinePlot& plot) {
  if (plot.series.empty()) return;
  const cv::Rect& area = f.area;
  int legend_w = 0;
  for (const PlotSeries& s : plot.series) legend_w = std::max(legend_w, text_size(s.label, 0.55).width);
  const int row_h = 24;
  const int box_w = legend_w + 60, box_h = row_h * static_cast<int>(plot.series.size()) + 10;
  const cv::Rect box = plot.legend_bottom_right
                           ? cv::Rect(area.x + area.width - 12 - box_w, area.y + area.height - 12 - box_h, box_w, box_h)
                           : cv::Rect(area.x + 12, area.y + 12, box_w, box_h);
  cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, box, kAxis, 1);
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const int y = box.y + 18 + row_h * static_cast<int>(k);
    cv::line(img, {box.x + 10, y - 5}, {box.x + 40, y - 5}, series_color(static_cast<int>(k)), 3, cv::LINE_AA);
    put_text(img, plot.series[k].label, {box.x + 48, y}, 0.55, kBlack);
  }
}

}  // namespace

cv::Mat render_line_plot(const LinePlot& plot) {
  const PlotFrame frame = plot_frame(plot);
  cv::Mat img(plot.height_px, plot.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_ticks(img, frame);
  draw_series(img, frame, plot.series);
  cv::rectangle(img, frame.area, kAxis, 1);
  draw_labels(img, frame, plot);
  draw_legend(img, frame, plot);
  return img;
}

cv::Mat render_path_panels(const OccupancyGrid& map, const std::vector<PathPanel>& panels, int columns) {
  if (panels.empty()) throw ParameterError("panels", "must not be empty");
  columns = std::max(1, std::min<int>(columns, static_cast<int>(panels.size())));
  const GridGeometry& g = map.geometry;
  const int scale = std::max(1, std::min(8, 480 / std::max(1, std::max(g.width, g.height))));
  const cv::Mat base = render_grid(map, scale);
  const int title_h = 34, pad = 8;
  const int cell_w = base.cols + 2 * pad, cell_h = base.rows + title_h + pad;
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int key_h = 30;
  cv::Mat img(rows * cell_h + key_h, columns * cell_w, CV_8UC3, cv::Scalar(255, 255, 255));
  {
    const int y = rows * cell_h + key_h / 2 + 2;
    cv::circle(img, {pad + 8, y - 4}, 6, cv::Scalar(0, 160, 0), cv::FILLED, cv::LINE_AA);
    put_text(img, "start", {pad + 20, y + 2}, 0.5, kBlack);
    cv::circle(img, {pad + 88, y - 4}, 6, cv::Scalar(0, 0, 200), cv::FILLED, cv::LINE_AA);
    put_text(img, "end of the strong path; faint lines: the other seeds", {pad + 100, y + 2}, 0.5, kBlack);
  }
  const int thick = std::max(2, scale / 2);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int r = static_cast<int>(k) / columns, c = static_cast<int>(k) % columns;
    const cv::Rect where(c * cell_w + pad, r * cell_h + title_h, base.cols, base.rows);
    cv::Mat panel = base.clone();
    const cv::Scalar colour = series_color(static_cast<int>(k));
    const PathPanel& p = panels[k];
    // Faint paths first (blended), then the first one strong on top.
    if (p.paths.size() > 1) {
      cv::Mat layer = panel.clone();
      for (std::size_t i = 1; i < p.paths.size(); ++i) {
        std::vector<cv::Point> pts;
        for (const Vec2& v : p.paths[i]) pts.push_back(to_pixel(g, v, scale));
        if (pts.size() >= 2) cv::polylines(layer, pts, false, colour, std::max(1, thick - 1), cv::LINE_AA);
      }
      cv::addWeighted(layer, 0.3, panel, 0.7, 0.0, panel);
    }
    if (!p.paths.empty() && p.paths.front().size() >= 2) {
      std::vector<cv::Point> pts;
      for (const Vec2& v : p.paths.front()) pts.push_back(to_pixel(g, v, scale));
      cv::polylines(panel, pts, false, colour, thick, cv::LINE_AA);
      cv::circle(panel, pts.front(), 3 * thick, cv::Scalar(0, 160, 0), cv::FILLED, cv::LINE_AA);
      cv::circle(panel, pts.back(), 3 * thick, cv::Scalar(0, 0, 200), cv::FILLED, cv::LINE_AA);
    }
    panel.copyTo(img(where));
    cv::rectangle(img, where, kAxis, 1);
    put_text(img, p.title, {where.x, r * cell_h + title_h - 10}, 0.6, kBlack, 1);
  }
  return img;
}

}  // namespace fhdrl
