#pragma once
/// An OctoMap (octomap::OcTree) backend behind the Mapper interface, for cross-checking and for
/// exporting .bt files to octovis. OctoMap itself stays out of this header.
///
/// Frame: the tree's frame is the map frame shifted by -geometry.origin, and the scan plane is
/// z = resolution / 2. OctoMap voxel k spans [k res, (k+1) res) around its centre (k + 1/2) res, so
/// with that shift voxel (x, y, 0) is exactly grid cell (x, y) and voxel centres are cell centres.
/// A .bt file written here is therefore in that shifted frame.
#include <fhdrl/mapping/mapper.hpp>

#include <memory>
#include <optional>

namespace fhdrl {

class OctoMapMapper final : public Mapper {
 public:
  /// An empty tree at geometry.resolution (metres); the projected grid has geometry's cells.
  /// Throws ParameterError for a bad config or an empty geometry.
  explicit OctoMapMapper(const GridGeometry& geometry, const MapperConfig& config = {});
  ~OctoMapMapper() override;
  OctoMapMapper(OctoMapMapper&&) noexcept;
  OctoMapMapper& operator=(OctoMapMapper&&) noexcept;

  /// Integrates one scan taken at sensor_pose (map frame, metres/radians).
  void integrate(const LaserScan& scan, const Pose2& sensor_pose) override;
  /// Grid cells whose centre voxel is known (cells, map frame).
  const OccupancyGrid& grid() const override;
  /// Bounding box (cells) of the cells whose grid() value changed in the last integrate(),
  /// found from OctoMap's own change detection.
  CellRect last_changed() const override;
  bool saturated_free(std::size_t index) const override;
  CellRect reset_cells(const std::vector<std::pair<Cell, CellState>>& cells) override;
  std::string name() const override { return "octomap"; }

  /// Log-odds of the voxel at a cell, or nullopt if unknown or off the grid.
  std::optional<float> log_odds(Cell c) const;
  /// Number of leaf voxels in the tree.
  std::size_t leaf_count() const;
  /// Writes the tree as an OctoMap binary .bt file (shifted frame, see the file comment). A cell
  /// reset_cells() set back to unknown and not observed since is a node at log-odds 0 there.
  /// Throws FileError naming the path when it cannot be written.
  void write_bt(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads an OctoMap binary .bt file and projects its z = resolution/2 slice onto geometry's cells
/// (as written by OctoMapMapper::write_bt): 100 occupied, 0 free, -1 absent.
/// Throws FileError when the file cannot be opened, FormatError when it is not a readable .bt
/// or its resolution differs from geometry.resolution.
OccupancyGrid read_bt(const std::string& path, const GridGeometry& geometry);

}  // namespace fhdrl
