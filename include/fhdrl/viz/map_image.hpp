#pragma once
/// Occupancy grids as images, and PNG output, shared by every picture fhdrl draws.
#include <fhdrl/core/grid_geometry.hpp>
#include <fhdrl/core/occupancy_grid.hpp>
#include <fhdrl/core/types.hpp>

#include <opencv2/core.hpp>

#include <string>

namespace fhdrl {

/// A BGR image (CV_8UC3) of the grid, each cell scale x scale pixels: free white, occupied black,
/// unknown grey. Grid row 0 is the image's bottom row, as map_server draws maps. scale >= 1.
cv::Mat render_grid(const OccupancyGrid& grid, int scale = 1);

/// The pixel of a map-frame point (metres) in an image from render_grid(…, scale) of a grid with
/// this geometry; points off the grid give pixels off the image.
cv::Point to_pixel(const GridGeometry& geometry, const Vec2& world, int scale);

/// A scale (pixels per cell, 1..8) that makes the longer side of the grid's image at least
/// min_side_px pixels when the grid is small, so small maps stay readable.
int readable_scale(const GridGeometry& geometry, int min_side_px = 800);

/// Writes img as a PNG at path atomically (encoded in memory, written to a temporary file beside
/// path, renamed over it); throws FileError naming path on any failure.
void write_png(const cv::Mat& img, const std::string& path);

}  // namespace fhdrl
