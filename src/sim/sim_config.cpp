#include <fhdrl/core/error.hpp>
#include <fhdrl/sim/sim_config.hpp>

#include <cmath>

namespace fhdrl {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void LidarConfig::validate() const {
  require(beams >= 1 && beams <= 100000, "lidar.beams", "in [1, 100000]", beams);
  require(non_negative(range_min), "lidar.range_min", ">= 0 metres", range_min);
  require(std::isfinite(range_max) && range_max > range_min, "lidar.range_max", "> range_min metres", range_max);
  require(positive(rate_hz), "lidar.rate_hz", "> 0 Hz", rate_hz);
  require(non_negative(noise_stddev), "lidar.noise_stddev", ">= 0 metres", noise_stddev);
  require(dropout >= 0.0 && dropout <= 1.0, "lidar.dropout", "a probability in [0, 1]", dropout);
  require(std::isfinite(mount_x), "lidar.mount_x", "finite metres", mount_x);
}

void DynamicObstaclesConfig::validate() const {
  require(count >= 0 && count <= 1000, "obstacles.count", "in [0, 1000]", count);
  require(positive(size), "obstacles.size", "> 0 metres", size);
  require(non_negative(speed), "obstacles.speed", ">= 0 m/s", speed);
  require(non_negative(min_start_distance), "obstacles.min_start_distance", ">= 0 metres", min_start_distance);
}

const char* to_string(DynamicObstaclesConfig::Shape shape) {
  return shape == DynamicObstaclesConfig::Shape::Box ? "box" : "cylinder";
}

const char* to_string(DynamicObstaclesConfig::Motion motion) {
  return motion == DynamicObstaclesConfig::Motion::Patrol ? "patrol" : "bounce";
}

DynamicObstaclesConfig::Shape parse_obstacle_shape(const std::string& name, const std::string& field) {
  if (name == "box") return DynamicObstaclesConfig::Shape::Box;
  if (name == "cylinder") return DynamicObstaclesConfig::Shape::Cylinder;
  throw ParameterError(field, "must be box or cylinder, got " + name);
}

DynamicObstaclesConfig::Motion parse_obstacle_motion(const std::string& name, const std::string& field) {
  if (name == "patrol") return DynamicObstaclesConfig::Motion::Patrol;
  if (name == "bounce") return DynamicObstaclesConfig::Motion::Bounce;
  throw ParameterError(field, "must be patrol or bounce, got " + name);
}

void OdometryNoiseConfig::validate() const {
  require(non_negative(translation_stddev), "odometry.translation_stddev", ">= 0", translation_stddev);
  require(non_negative(rotation_stddev), "odometry.rotation_stddev", ">= 0", rotation_stddev);
}

void LocalizationErrorConfig::validate() const {
  require(non_negative(error_xy_m) && error_xy_m <= 1.0, "localization.error_xy_m", "in [0, 1] m", error_xy_m);
  require(non_negative(error_yaw_rad) && error_yaw_rad <= 0.5, "localization.error_yaw_rad", "in [0, 0.5] rad",
          error_yaw_rad);
  require(positive(correlation_time_s) && correlation_time_s <= 1e6, "localization.correlation_time_s",
          "in (0, 1e6] s", correlation_time_s);
}

void SimConfig::validate() const {
  require(positive(physics_hz) && physics_hz <= 10000.0, "physics_hz", "in (0, 10000] Hz", physics_hz);
  require(velocity_iterations >= 1 && velocity_iterations <= 100, "sim.velocity_iterations", "in [1, 100]",
          velocity_iterations);
  require(position_iterations >= 1 && position_iterations <= 100, "sim.position_iterations", "in [1, 100]",
          position_iterations);
  robot.validate();
  lidar.validate();
  require(lidar.rate_hz <= physics_hz, "lidar.rate_hz", "<= physics_hz", lidar.rate_hz);
  obstacles.validate();
  odometry.validate();
  localization.validate();
}

}  // namespace fhdrl
