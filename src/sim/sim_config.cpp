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

void OdometryNoiseConfig::validate() const {
  require(non_negative(translation_stddev), "odometry.translation_stddev", ">= 0", translation_stddev);
  require(non_negative(rotation_stddev), "odometry.rotation_stddev", ">= 0", rotation_stddev);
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
}

}  // namespace fhdrl
