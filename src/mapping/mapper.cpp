#include <fhdrl/core/error.hpp>
#include <fhdrl/mapping/log_odds_mapper.hpp>
#include <fhdrl/mapping/mapper.hpp>
#include <fhdrl/mapping/octomap_mapper.hpp>

#include "mapping/beam_model.hpp"

namespace fhdrl {

void MapperConfig::validate() const {
  require(prob_hit > 0.5 && prob_hit < 1.0, "MapperConfig.prob_hit", "in (0.5, 1)", prob_hit);
  require(prob_miss > 0.0 && prob_miss < 0.5, "MapperConfig.prob_miss", "in (0, 0.5)", prob_miss);
  require(occupancy_threshold > 0.0 && occupancy_threshold < 1.0, "MapperConfig.occupancy_threshold", "in (0, 1)",
          occupancy_threshold);
  require(clamp_min > 0.0 && clamp_min < occupancy_threshold, "MapperConfig.clamp_min",
          "in (0, occupancy_threshold)", clamp_min);
  require(clamp_max > occupancy_threshold && clamp_max < 1.0, "MapperConfig.clamp_max",
          "in (occupancy_threshold, 1)", clamp_max);
  require(hit_extension >= 0.0 && hit_extension <= 0.01, "MapperConfig.hit_extension", "in [0, 0.01] metres",
          hit_extension);
  require(range_noise_stddev >= 0.0 && range_noise_stddev <= 0.1, "MapperConfig.range_noise_stddev",
          "in [0, 0.1] metres", range_noise_stddev);
}

void hit_cells(const LaserScan& scan, const Pose2& sensor_pose, const GridGeometry& geometry,
               const MapperConfig& config, std::vector<std::int64_t>& out) {
  out.assign(scan.size(), -1);
  if (!sensor_pose.position().allFinite() || !std::isfinite(sensor_pose.yaw)) return;
  mapping_detail::for_each_beam(scan, sensor_pose, config.hit_extension, mapping_detail::hit_offset(config),
                                [&](const Vec2& end, const Vec2&, bool hit, std::size_t beam) {
    if (!hit) return;
    const Cell c = geometry.cell_of(end);
    if (geometry.contains(c)) out[beam] = static_cast<std::int64_t>(geometry.index(c));
  });
}

std::unique_ptr<Mapper> make_mapper(const std::string& name, const GridGeometry& geometry,
                                    const MapperConfig& config) {
  if (name == "logodds") return std::make_unique<LogOddsMapper>(geometry, config);
  if (name == "octomap") return std::make_unique<OctoMapMapper>(geometry, config);
  throw ParameterError("mapper", "must be \"logodds\" or \"octomap\", got \"" + name + "\"");
}

}  // namespace fhdrl
