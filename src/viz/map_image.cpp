#include <fhdrl/viz/map_image.hpp>

#include <fhdrl/core/error.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

namespace fhdrl {

cv::Mat render_grid(const OccupancyGrid& grid, int scale) {
  assert(scale >= 1);
  const GridGeometry& g = grid.geometry;
  cv::Mat cells(g.height, g.width, CV_8UC3);
  for (int y = 0; y < g.height; ++y) {
    cv::Vec3b* row = cells.ptr<cv::Vec3b>(g.height - 1 - y);
    for (int x = 0; x < g.width; ++x) {
      switch (grid.state({x, y})) {
        case CellState::Free: row[x] = cv::Vec3b(255, 255, 255); break;
        case CellState::Occupied: row[x] = cv::Vec3b(0, 0, 0); break;
        case CellState::Unknown: row[x] = cv::Vec3b(160, 160, 160); break;
      }
    }
  }
  if (scale == 1) return cells;
  cv::Mat big;
  cv::resize(cells, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return big;
}

cv::Point to_pixel(const GridGeometry& geometry, const Vec2& world, int scale) {
  const double cx = (world.x() - geometry.origin.x()) / geometry.resolution;
  const double cy = (world.y() - geometry.origin.y()) / geometry.resolution;
  return {static_cast<int>(std::floor(cx * scale)), static_cast<int>(std::floor((geometry.height - cy) * scale))};
}

int readable_scale(const GridGeometry& geometry, int min_side_px) {
  const int side = std::max(1, std::max(geometry.width, geometry.height));
  return std::clamp((min_side_px + side - 1) / side, 1, 8);
}

void write_png(const cv::Mat& img, const std::string& path) {
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = !img.empty() && cv::imencode(".png", img, bytes);
  } catch (const cv::Exception& e) {
    throw FileError(path, std::string("cannot encode PNG: ") + e.what());
  }
  if (!ok) throw FileError(path, "cannot encode an empty or unsupported image as PNG");
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace fhdrl
