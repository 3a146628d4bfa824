#pragma once
/// The native mapper: a dense float log-odds grid updated by 2D exact grid traversal.
#include <fhdrl/mapping/mapper.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace fhdrl {

class LogOddsMapper final : public Mapper {
 public:
  /// An all-unknown map over geometry (cells, metres, map frame). Throws ParameterError for a bad
  /// config or an empty geometry.
  explicit LogOddsMapper(const GridGeometry& geometry, const MapperConfig& config = {});

  /// Integrates one scan taken at sensor_pose (map frame, metres/radians); does not allocate.
  void integrate(const LaserScan& scan, const Pose2& sensor_pose) override;
  /// The map as ROS int8 (cells, map frame).
  const OccupancyGrid& grid() const override { return grid_; }
  /// Bounding box (cells) of the cells whose grid() value changed in the last integrate().
  CellRect last_changed() const override { return changed_; }
  bool saturated_free(std::size_t index) const override;
  CellRect reset_cells(const std::vector<std::pair<Cell, CellState>>& cells) override;
  std::string name() const override { return "logodds"; }

  /// Log-odds of a cell (natural log of p / (1 - p)), or nullopt if it was never observed or lies off the grid.
  std::optional<float> log_odds(Cell c) const;

 private:
  // Log-odds and scan stamp side by side: one cache line per visited cell instead of two.
  struct CellEvidence {
    float log_odds = 0.0f;
    // A cell already updated in the current scan carries the scan's epoch: no per-scan set to clear.
    std::uint32_t stamp = 0;
  };

  void apply(CellEvidence& cell, std::size_t index, float delta);
  void trace_free(const Vec2& from, const Vec2& to);

  GridGeometry geometry_;
  OccupancyGrid grid_;
  std::vector<CellEvidence> cells_;
  std::uint32_t epoch_ = 0;
  float hit_ = 0.0f, miss_ = 0.0f, min_ = 0.0f, max_ = 0.0f, threshold_ = 0.0f;
  double hit_extension_ = 0.0;
  double hit_offset_ = 0.0;
  CellRect changed_;
  int changed_x0_ = 0, changed_y0_ = 0, changed_x1_ = 0, changed_y1_ = 0;
};

}  // namespace fhdrl
