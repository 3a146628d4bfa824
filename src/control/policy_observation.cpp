#include <fhdrl/control/policy_observation.hpp>
#include <fhdrl/core/error.hpp>
#include <fhdrl/core/text.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

namespace fhdrl {
namespace {

constexpr const char* kObsVersion = "1";
constexpr const char* kObsLayout = "min_pooled_lidar[sectors],goal_distance,goal_angle,prev_v,prev_omega";
constexpr const char* kObsLayoutClosing =
    "min_pooled_lidar[sectors],goal_distance,goal_angle,prev_v,prev_omega,yaw_aligned_closing_rate[sectors]";
constexpr const char* kRangeScaling = "min(range,range_max)/range_max; no return or empty sector -> 1";
constexpr const char* kGoalEncoding =
    "min(d,goal_distance_max)/goal_distance_max; atan2(goal in robot frame, REP-103)/pi";
constexpr const char* kActionScaling = "v=(a0+1)/2*max_v; omega=a1*max_omega; a=tanh outputs clipped to [-1,1]";
constexpr const char* kActionScalingReverse =
    "v=a0*max_v if a0>=0 else a0*max_reverse_v; omega=a1*max_omega; a=tanh outputs clipped to [-1,1]";

float clip_unit(float a) { return std::min(1.0f, std::max(-1.0f, a)); }

// The sector of a robot-frame angle: `sectors` equal sectors counter-clockwise, sector 0 centred on
// the heading (shifted by half a sector); the small epsilon keeps a beam exactly on a boundary (e.g.
// 7.5 deg with 24 sectors) deterministic across platforms.
int sector_of(double angle, int sectors) {
  const double width = 2.0 * M_PI / sectors;
  double a = std::fmod(angle + 0.5 * width + 1e-9, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return std::min(sectors - 1, static_cast<int>(a / width));
}

}  // namespace

void PolicyObservationConfig::validate() const {
  require(sectors >= 1 && sectors <= 360, "observation.sectors", "in [1, 360]", sectors);
  require(std::isfinite(range_max) && range_max > 0.0, "observation.range_max", "> 0 metres", range_max);
  require(std::isfinite(goal_distance_max) && goal_distance_max > 0.0, "observation.goal_distance_max",
          "> 0 metres", goal_distance_max);
  require(std::isfinite(max_v) && max_v > 0.0, "observation.max_v", "> 0 m/s", max_v);
  require(std::isfinite(max_omega) && max_omega > 0.0, "observation.max_omega", "> 0 rad/s", max_omega);
  require(std::isfinite(max_reverse_v) && max_reverse_v >= 0.0, "observation.max_reverse_v", ">= 0 m/s",
          max_reverse_v);
  require(std::isfinite(closing_scale) && closing_scale > 0.0, "observation.closing_scale", "> 0 metres",
          closing_scale);
}

PolicyObservationConfig observation_config_from_metadata(const std::map<std::string, std::string>& metadata,
                                                         const std::string& path) {
  auto text = [&](const char* key) -> const std::string& {
    const auto it = metadata.find(key);
    if (it == metadata.end())
      throw FormatError(path, "weights metadata lacks '" + std::string(key) +
                                  "': not an fhdrl TD3 actor (or written by an older fhdrl)");
    return it->second;
  };
  auto numeric = [&](const char* key) {
    const std::string& s = text(key);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !std::isfinite(v))
      throw FormatError(path, "weights metadata '" + std::string(key) + "' is '" + s + "', not a number");
    return v;
  };
  PolicyObservationConfig c;
  const double sectors = numeric(kObsSectorsKey);
  if (sectors != std::floor(sectors) || sectors < 1 || sectors > 360)
    throw FormatError(path, "weights metadata 'fhdrl.obs.sectors' must be an integer in [1, 360]");
  c.sectors = static_cast<int>(sectors);
  // The beam count the actor was trained with: pooling adapts to another lidar, but a count that
  // cannot fill every sector (0, say) is no lidar the file could have been trained on.
  if (metadata.count(kObsBeamsKey)) {
    const double beams = numeric(kObsBeamsKey);
    if (beams != std::floor(beams) || beams < sectors || beams > 100000)
      throw FormatError(path, "weights metadata 'fhdrl.obs.beams' is '" + text(kObsBeamsKey) +
                                  "': must be a whole number from fhdrl.obs.sectors (" + text(kObsSectorsKey) +
                                  ") to 100000");
  }
  c.range_max = numeric(kObsRangeMaxKey);
  c.goal_distance_max = numeric(kObsGoalDistanceMaxKey);
  c.max_v = numeric(kActionMaxVKey);
  c.max_omega = numeric(kActionMaxOmegaKey);
  if (metadata.count(kActionMaxReverseVKey)) c.max_reverse_v = numeric(kActionMaxReverseVKey);
  const auto closing = metadata.find(kObsClosingRateKey);
  if (closing != metadata.end()) {
    if (closing->second != "0" && closing->second != "1")
      throw FormatError(path, "weights metadata 'fhdrl.obs.closing_rate' is '" + closing->second + "', not 0 or 1");
    c.closing_rate = closing->second == "1";
    if (c.closing_rate) c.closing_scale = numeric(kObsClosingScaleKey);
  }
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw FormatError(path, std::string("weights metadata describes an invalid observation: ") + e.what());
  }
  return c;
}

PolicyObservation::PolicyObservation(const PolicyObservationConfig& config)
    : config_((config.validate(), config)), closing_(config_.sectors, config_.range_max) {}

void PolicyObservation::update_sector_table(const LaserScan& scan) {
  const bool same = beam_sector_.size() == scan.size() && cached_angle_min_ == scan.angle_min &&
                    cached_increment_ == scan.angle_increment;
  if (same) return;
  beam_sector_.resize(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) beam_sector_[i] = sector_of(scan.angle(i), config_.sectors);
  cached_angle_min_ = scan.angle_min;
  cached_increment_ = scan.angle_increment;
}

void PolicyObservation::pool_scan(const LaserScan& scan, float* out) {
  update_sector_table(scan);
  std::fill(out, out + config_.sectors, 1.0f);
  const float scale = static_cast<float>(1.0 / config_.range_max);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float r = scan.ranges[i];
    if (!LaserScan::is_hit(r)) continue;
    const float v = std::min(1.0f, std::max(0.0f, r * scale));
    float& slot = out[beam_sector_[i]];
    slot = std::min(slot, v);
  }
}

void PolicyObservation::build(const LaserScan& scan, const Pose2& robot, const Vec2& goal,
                              const Twist& previous_command, float* out) {
  pool_scan(scan, out);
  const Vec2 delta = goal - robot.position();
  const double distance = delta.norm();
  const double angle = distance > 0.0 ? wrap_angle(std::atan2(delta.y(), delta.x()) - robot.yaw) : 0.0;
  const int s = config_.sectors;
  out[s] = static_cast<float>(std::min(distance, config_.goal_distance_max) / config_.goal_distance_max);
  out[s + 1] = static_cast<float>(angle / M_PI);
  out[s + 2] = static_cast<float>(
      std::clamp(previous_command.v / config_.max_v, -config_.max_reverse_v / config_.max_v, 1.0));
  out[s + 3] = static_cast<float>(std::clamp(previous_command.omega / config_.max_omega, -1.0, 1.0));
  if (!config_.closing_rate) return;
  float* rate = out + s + 4;
  closing_.update(scan, robot.yaw, rate);
  const float gain = static_cast<float>(1.0 / config_.closing_scale);
  for (int k = 0; k < s; ++k) rate[k] = std::min(1.0f, std::max(-1.0f, rate[k] * gain));
}

SectorClosing::SectorClosing(int sectors, double range_max) : sectors_(sectors), range_max_(range_max) {
  require(sectors >= 1 && sectors <= 360, "observation.sectors", "in [1, 360]", sectors);
  require(std::isfinite(range_max) && range_max > 0.0, "observation.range_max", "> 0 metres", range_max);
  now_.assign(static_cast<std::size_t>(sectors), 0.0f);
  before_.assign(static_cast<std::size_t>(sectors), 0.0f);
}

void SectorClosing::update(const LaserScan& scan, double yaw, float* out) {
  const float cap = static_cast<float>(range_max_);
  auto pool = [&](const std::vector<float>& ranges, double angle_min, double increment, double shift,
                  std::vector<float>& pooled) {
    std::fill(pooled.begin(), pooled.end(), cap);
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      const float r = ranges[i];
      if (!LaserScan::is_hit(r)) continue;
      const double angle = angle_min + increment * static_cast<double>(i) + shift;
      float& slot = pooled[static_cast<std::size_t>(sector_of(angle, sectors_))];
      slot = std::min(slot, std::min(cap, std::max(0.0f, r)));
    }
  };
  if (has_previous_) {
    pool(scan.ranges, scan.angle_min, scan.angle_increment, 0.0, now_);
    // A previous beam at robot-frame angle a pointed at map angle a + previous_yaw, which the
    // robot now sees at a + previous_yaw - yaw.
    pool(previous_ranges_, previous_angle_min_, previous_increment_, wrap_angle(previous_yaw_ - yaw), before_);
    for (int k = 0; k < sectors_; ++k) out[k] = before_[static_cast<std::size_t>(k)] - now_[static_cast<std::size_t>(k)];
  } else {
    std::fill(out, out + sectors_, 0.0f);
  }
  previous_ranges_.assign(scan.ranges.begin(), scan.ranges.end());
  previous_angle_min_ = scan.angle_min;
  previous_increment_ = scan.angle_increment;
  previous_yaw_ = yaw;
  has_previous_ = true;
}

Twist PolicyObservation::action_to_command(const float* action) const {
  const double a0 = clip_unit(action[0]);
  const double a1 = clip_unit(action[1]);
  if (config_.max_reverse_v > 0.0)
    return {a0 >= 0.0 ? a0 * config_.max_v : a0 * config_.max_reverse_v, a1 * config_.max_omega};
  return {(a0 + 1.0) * 0.5 * config_.max_v, a1 * config_.max_omega};
}

void PolicyObservation::command_to_action(const Twist& command, float* action) const {
  const double v = std::clamp(command.v, -config_.max_reverse_v, config_.max_v);
  double a0 = 0.0;
  if (config_.max_reverse_v > 0.0)
    a0 = v >= 0.0 ? v / config_.max_v : v / config_.max_reverse_v;
  else
    a0 = 2.0 * v / config_.max_v - 1.0;
  action[0] = static_cast<float>(clip_unit(a0));
  action[1] = static_cast<float>(clip_unit(command.omega / config_.max_omega));
}

double PolicyObservation::min_range(const LaserScan& scan) {
  double best = std::numeric_limits<double>::infinity();
  for (const float r : scan.ranges)
    if (LaserScan::is_hit(r)) best = std::min(best, static_cast<double>(r));
  return best;
}

std::map<std::string, std::string> PolicyObservation::metadata(int beams) const {
  std::map<std::string, std::string> m = {
      {kObsVersionKey, kObsVersion},
      {kObsLayoutKey, config_.closing_rate ? kObsLayoutClosing : kObsLayout},
      {kObsSectorsKey, std::to_string(config_.sectors)},
      {kObsBeamsKey, std::to_string(beams)},
      {kObsRangeMaxKey, format_general(config_.range_max)},
      {kObsRangeScalingKey, kRangeScaling},
      {kObsGoalDistanceMaxKey, format_general(config_.goal_distance_max)},
      {kObsGoalEncodingKey, kGoalEncoding},
      {kActionMaxVKey, format_general(config_.max_v)},
      {kActionMaxOmegaKey, format_general(config_.max_omega)},
      {kActionScalingKey, config_.max_reverse_v > 0.0 ? kActionScalingReverse : kActionScaling},
      {kObsClosingRateKey, config_.closing_rate ? "1" : "0"},
  };
  if (config_.closing_rate) m[kObsClosingScaleKey] = format_general(config_.closing_scale);
  if (config_.max_reverse_v > 0.0) m[kActionMaxReverseVKey] = format_general(config_.max_reverse_v);
  return m;
}

void PolicyObservation::check_metadata(const std::map<std::string, std::string>& metadata,
                                       const std::string& path) const {
  const auto expected = this->metadata();
  for (const auto& [key, value] : expected) {
    if (key == kObsBeamsKey) continue;  // pooling adapts to any beam count
    const auto it = metadata.find(key);
    // Files written before the closing rate existed have none.
    if (key == kObsClosingRateKey && it == metadata.end() && value == "0") continue;
    if (it == metadata.end())
      throw FormatError(path, "weights metadata lacks '" + std::string(key) +
                                  "': not an fhdrl TD3 actor for this observation layout");
    if (it->second != value)
      throw FormatError(path, "weights metadata '" + std::string(key) + "' is '" + it->second +
                                  "' but this controller's observation expects '" + value + "'");
  }
}

}  // namespace fhdrl
