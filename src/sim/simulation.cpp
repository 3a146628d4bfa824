#include <fhdrl/core/error.hpp>
#include <fhdrl/core/grid_line.hpp>
#include <fhdrl/core/rng.hpp>
#include <fhdrl/sim/simulation.hpp>
#include <fhdrl/sim/start_pose.hpp>
#include <fhdrl/sim/static_geometry.hpp>

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace fhdrl {
namespace {

// Fixture tags in b2FixtureUserData::pointer.
constexpr std::uintptr_t kStaticTag = 0;
constexpr std::uintptr_t kRobotTag = 1;
constexpr std::uintptr_t kFirstObstacleTag = 2;

// Streams of Rng::derive, one per consumer, so adding draws in one never shifts another.
constexpr std::uint64_t kPlacementStream = 1;
constexpr std::uint64_t kMotionStream = 2;
constexpr std::uint64_t kLidarStream = 3;
constexpr std::uint64_t kOdometryStream = 4;
constexpr std::uint64_t kLocalizationStream = 5;

double clamp_abs(double v, double limit) { return std::clamp(v, -limit, limit); }

// Counts contact episodes: a begin while no contact of the same kind touches the robot.
class ContactCounter : public b2ContactListener {
 public:
  explicit ContactCounter(std::vector<std::uint8_t>* obstacle_touching) : obstacle_touching_(obstacle_touching) {}

  void BeginContact(b2Contact* contact) override { update(contact, +1); }
  void EndContact(b2Contact* contact) override { update(contact, -1); }

  int static_episodes = 0;
  int dynamic_episodes = 0;
  int static_touching = 0;
  int dynamic_touching = 0;

 private:
  void update(b2Contact* contact, int delta) {
    std::uintptr_t a = contact->GetFixtureA()->GetUserData().pointer;
    std::uintptr_t b = contact->GetFixtureB()->GetUserData().pointer;
    if (b == kRobotTag) std::swap(a, b);
    if (a != kRobotTag) return;
    if (b == kStaticTag) {
      if (delta > 0 && static_touching == 0) ++static_episodes;
      static_touching += delta;
    } else {
      if (delta > 0 && dynamic_touching == 0) ++dynamic_episodes;
      dynamic_touching += delta;
      (*obstacle_touching_)[b - kFirstObstacleTag] = static_cast<std::uint8_t>(
          (*obstacle_touching_)[b - kFirstObstacleTag] + delta);
    }
  }
  std::vector<std::uint8_t>* obstacle_touching_;
};

// Nearest hit of a b2World::RayCast, ignoring the robot.
class NearestHit : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float fraction) override {
    if (fixture->GetUserData().pointer == kRobotTag) return -1.0f;
    best = std::min(best, fraction);
    return fraction;
  }
  float best = 1.0f;
};

struct Obstacle {
  b2Body* body = nullptr;
  Vec2 velocity{0.0, 0.0};   // m/s, map frame
  Vec2 waypoints[2];         // Patrol ends, Box2D frame
  int target = 1;
  bool was_touching = false; // robot contact in the previous step
};

}  // namespace

struct Simulation::Impl {
  SimConfig cfg;
  GridGeometry geometry;
  Vec2 offset;                          // map frame = Box2D frame + offset (keeps floats small)
  std::vector<std::uint8_t> solid;      // per cell, 1 where solid
  // The grid with a one-cell border, (width + 2) x (height + 2), for the lidar's grid walk.
  static constexpr std::uint8_t kWalkClear = 0, kWalkSolid = 1, kWalkExit = 2;
  std::vector<std::uint8_t> walk;
  // Per cell of `walk`: the Chebyshev distance in cells to the nearest cell that is not clear
  // (solid or exit), capped at 254; 0 on those cells. A walk from a cell of clearance c enters only
  // clear cells in its next c - 1 steps (each step moves one cell in x or y).
  std::vector<std::uint8_t> clearance;
  std::vector<std::uint8_t> obstacle_free;  // cells where an obstacle centre may go
  std::size_t static_fixtures = 0;
  std::size_t solid_cells = 0;
  double dt = 0.01;

  std::vector<std::uint8_t> obstacle_touching;
  ContactCounter contacts{&obstacle_touching};
  b2World world{b2Vec2(0.0f, 0.0f)};   // declared after contacts: destroyed first
  b2Body* robot = nullptr;
  std::vector<Obstacle> obstacles;
  double obstacle_half = 0.0;           // half side or radius, metres
  double obstacle_bound = 0.0;          // circumscribed radius, metres

  Rng motion_rng{0}, lidar_rng{0}, odom_rng{0}, loc_rng{0};

  std::int64_t steps = 0;
  std::int64_t scans_done = 0;
  std::int64_t next_scan_step = 0;
  bool scan_ready = false;
  LaserScan periodic_scan, on_demand_scan;
  std::vector<double> beam_cos, beam_sin;  // robot frame

  Twist command;    // limited, as applied
  Twist achieved;
  Pose2 last_pose;
  Pose2 odom;
  Pose2 loc_error{0.0, 0.0, 0.0};  // estimate minus truth, map frame (x, y, yaw)
  Pose2 estimate;
  double distance = 0.0;

  // Clamps the localization error to its bounds: the position error's norm and the yaw error.
  void clamp_loc_error() {
    const LocalizationErrorConfig& lc = cfg.localization;
    const double r = std::hypot(loc_error.x, loc_error.y);
    if (r > lc.error_xy_m) {
      const double k = r > 0.0 ? lc.error_xy_m / r : 0.0;
      loc_error.x *= k;
      loc_error.y *= k;
    }
    loc_error.yaw = std::clamp(loc_error.yaw, -lc.error_yaw_rad, lc.error_yaw_rad);
  }
  // Stationary draw (start) or one exact Ornstein-Uhlenbeck step of dt (decay = exp(-dt/tau)).
  void draw_loc_error(double decay) {
    const LocalizationErrorConfig& lc = cfg.localization;
    const double kick = std::sqrt(std::max(0.0, 1.0 - decay * decay));
    const double sxy = 0.5 * lc.error_xy_m, syaw = 0.5 * lc.error_yaw_rad;
    loc_error.x = decay * loc_error.x + kick * loc_rng.normal(0.0, sxy);
    loc_error.y = decay * loc_error.y + kick * loc_rng.normal(0.0, sxy);
    loc_error.yaw = decay * loc_error.yaw + kick * loc_rng.normal(0.0, syaw);
    clamp_loc_error();
  }
  // The pose the robot believes: truth plus the localization error when that is on, else the
  // odometry (dead reckoning, drifting without bound when its noise is on; the truth when off).
  void update_estimate() {
    if (cfg.localization.enabled())
      estimate = {last_pose.x + loc_error.x, last_pose.y + loc_error.y, wrap_angle(last_pose.yaw + loc_error.yaw)};
    else
      estimate = odom;
  }

  Pose2 to_map(const b2Body* body) const {
    const b2Vec2 p = body->GetPosition();
    return {p.x + offset.x(), p.y + offset.y(), wrap_angle(body->GetAngle())};
  }
  b2Vec2 to_box2d(const Vec2& p) const {
    return {static_cast<float>(p.x() - offset.x()), static_cast<float>(p.y() - offset.y())};
  }

  void build_static(const OccupancyGrid& grid);
  void build_clearance();
  void build_robot(const Pose2& start);
  void place_obstacles(const Pose2& start, Rng& rng);
  bool obstacle_blocked(std::size_t self, const Vec2& centre) const;
  bool in_sight(const Vec2& a, const Vec2& b) const;
  void move_obstacles();
  std::int64_t scan_step(std::int64_t n) const {
    return static_cast<std::int64_t>(std::ceil(static_cast<double>(n) * cfg.physics_hz / cfg.lidar.rate_hz - 1e-9));
  }
  double static_range(const Vec2& origin, const Vec2& dir, double max_range) const;
  void mark_obstacle_beams(const Vec2& o, double yaw);
  void cast(LaserScan& scan);
  std::vector<std::uint64_t> beam_obstacles;  // per beam, bit j: obstacle j may meet the beam
};

void Simulation::Impl::build_static(const OccupancyGrid& grid) {
  const bool unknown_solid = cfg.treat_unknown_as_solid;
  std::vector<CellRect> rects = merge_solid_cells(grid, unknown_solid);
  if (unknown_solid) {
    const int thickness = std::max(1, static_cast<int>(std::ceil(0.2 / geometry.resolution)));
    for (const CellRect& r : boundary_rects(geometry, thickness)) rects.push_back(r);
  }
  b2BodyDef def;
  def.type = b2_staticBody;
  b2Body* walls = world.CreateBody(&def);
  const double res = geometry.resolution;
  for (const CellRect& r : rects) {
    b2PolygonShape box;
    const b2Vec2 centre(static_cast<float>(0.5 * (r.x0 + r.x1) * res), static_cast<float>(0.5 * (r.y0 + r.y1) * res));
    box.SetAsBox(static_cast<float>(0.5 * (r.x1 - r.x0) * res), static_cast<float>(0.5 * (r.y1 - r.y0) * res), centre,
                 0.0f);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.friction = 0.0f;
    fd.userData.pointer = kStaticTag;
    walls->CreateFixture(&fd);
  }
  static_fixtures = rects.size();
  solid.resize(geometry.size());
  for (std::size_t i = 0; i < geometry.size(); ++i) solid[i] = is_solid_cell(grid, geometry.cell(i), unknown_solid);
  solid_cells = count_solid_cells(grid, unknown_solid);
  const int w = geometry.width, h = geometry.height;
  walk.assign(static_cast<std::size_t>(w + 2) * (h + 2), unknown_solid ? kWalkSolid : kWalkExit);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      walk[static_cast<std::size_t>(y + 1) * (w + 2) + (x + 1)] =
          solid[static_cast<std::size_t>(y) * w + x] ? kWalkSolid : kWalkClear;
  build_clearance();
}

// Two-pass chamfer transform with unit weights on all 8 neighbours: exact for the Chebyshev
// distance. The padded border is never clear, so the inner loops need no bounds checks. Each pass
// takes a row's three neighbours in the previous row first (independent per cell: vectorisable),
// then its neighbour in the same row in scan order, which is the same minimum as the textbook
// cell-by-cell pass. Clear cells start at 254 so that "+ 1" never leaves the byte.
void Simulation::Impl::build_clearance() {
  const std::ptrdiff_t W = geometry.width + 2, H = geometry.height + 2;
  clearance.resize(walk.size());
  for (std::size_t i = 0; i < walk.size(); ++i) clearance[i] = walk[i] == kWalkClear ? 254 : 0;
  auto from_row = [&](std::uint8_t* row, const std::uint8_t* other) {
    for (std::ptrdiff_t x = 1; x + 1 < W; ++x) {
      const std::uint8_t m = std::min(std::min(other[x - 1], other[x]), other[x + 1]);
      row[x] = std::min<std::uint8_t>(row[x], static_cast<std::uint8_t>(m + 1));
    }
  };
  for (std::ptrdiff_t y = 1; y + 1 < H; ++y) {
    std::uint8_t* row = &clearance[static_cast<std::size_t>(y * W)];
    from_row(row, row - W);
    for (std::ptrdiff_t x = 1; x + 1 < W; ++x) row[x] = std::min<std::uint8_t>(row[x], row[x - 1] + 1);
  }
  for (std::ptrdiff_t y = H - 2; y >= 1; --y) {
    std::uint8_t* row = &clearance[static_cast<std::size_t>(y * W)];
    from_row(row, row + W);
    for (std::ptrdiff_t x = W - 2; x >= 1; --x) row[x] = std::min<std::uint8_t>(row[x], row[x + 1] + 1);
  }
}

void Simulation::Impl::build_robot(const Pose2& start) {
  const RobotDescription& rc = cfg.robot;
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position = to_box2d(start.position());
  def.angle = static_cast<float>(start.yaw);
  def.allowSleep = false;
  robot = world.CreateBody(&def);
  b2PolygonShape box;
  b2CircleShape disc;
  b2FixtureDef fd;
  if (rc.disc_footprint) {
    disc.m_radius = static_cast<float>(rc.circumscribed_radius());
    fd.shape = &disc;
    fd.density = static_cast<float>(rc.mass / (M_PI * rc.circumscribed_radius() * rc.circumscribed_radius()));
  } else {
    box.SetAsBox(static_cast<float>(0.5 * rc.length), static_cast<float>(0.5 * rc.width));
    fd.shape = &box;
    fd.density = static_cast<float>(rc.mass / (rc.length * rc.width));
  }
  fd.friction = 0.0f;  // lets the robot slide along a wall it grazes instead of sticking
  fd.userData.pointer = kRobotTag;
  robot->CreateFixture(&fd);
}

bool Simulation::Impl::obstacle_blocked(std::size_t self, const Vec2& centre) const {
  const Cell c = geometry.cell_of(centre + offset);
  if (!geometry.contains(c) || !obstacle_free[geometry.index(c)]) return true;
  const double gap = 2.0 * obstacle_half;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    if (j == self) continue;
    const b2Vec2 q = obstacles[j].body->GetPosition();
    if (std::abs(q.x - centre.x()) < gap && std::abs(q.y - centre.y()) < gap) return true;
  }
  return false;
}

// Every cell the segment a -> b crosses (Box2D world frame) is free for an obstacle.
bool Simulation::Impl::in_sight(const Vec2& a, const Vec2& b) const {
  auto free = [&](Cell c) { return geometry.contains(c) && obstacle_free[geometry.index(c)] != 0; };
  const double res = geometry.resolution;
  const Vec2 pa = (a + offset - geometry.origin) / res, pb = (b + offset - geometry.origin) / res;
  GridRay ray = GridRay::in_cells(pa.x(), pa.y(), pb.x() - pa.x(), pb.y() - pa.y());
  const Cell end = geometry.cell_of(b + offset);
  if (!free(ray.cell)) return false;
  while (ray.cell != end && ray.exit_t() <= 1.0) {
    ray.advance();
    if (!free(ray.cell)) return false;
  }
  return true;
}

void Simulation::Impl::place_obstacles(const Pose2& start, Rng& rng) {
  const DynamicObstaclesConfig& oc = cfg.obstacles;
  obstacle_half = 0.5 * oc.size;
  obstacle_bound = oc.shape == DynamicObstaclesConfig::Shape::Box ? obstacle_half * std::sqrt(2.0) : obstacle_half;
  // Half a cell diagonal of margin makes a cell-centre test safe for any centre inside the cell.
  {
    OccupancyGrid view(geometry);
    for (std::size_t i = 0; i < geometry.size(); ++i) view.data[i] = solid[i] ? OccupancyGrid::kOccupied : 0;
    footprint_free_mask(view, obstacle_bound + 0.5 * std::sqrt(2.0) * geometry.resolution,
                        cfg.treat_unknown_as_solid, obstacle_free);
  }
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < obstacle_free.size(); ++i)
    if (obstacle_free[i]) candidates.push_back(i);
  const double keep_off_robot =
      std::max(oc.min_start_distance, cfg.robot.circumscribed_radius() + obstacle_bound + 0.1);
  obstacle_touching.assign(static_cast<std::size_t>(oc.count), 0);
  const int max_tries = 1000 * oc.count;
  for (int tries = 0; static_cast<int>(obstacles.size()) < oc.count; ++tries) {
    if (candidates.empty() || tries >= max_tries) {
      std::ostringstream os;
      os << "obstacles.count: placed only " << obstacles.size() << " of " << oc.count << " obstacles of size "
         << oc.size << " m at least " << keep_off_robot << " m from the start";
      throw Error(os.str());
    }
    const Vec2 p_map = geometry.center(geometry.cell(candidates[rng.uniform_int(candidates.size())]));
    if ((p_map - start.position()).norm() < keep_off_robot) continue;
    const Vec2 p = p_map - offset;
    if (obstacle_blocked(obstacles.size(), p)) continue;
    b2BodyDef def;
    def.type = b2_kinematicBody;
    def.position = to_box2d(p_map);
    def.allowSleep = false;
    Obstacle ob;
    ob.body = world.CreateBody(&def);
    b2PolygonShape box;
    b2CircleShape disc;
    b2FixtureDef fd;
    if (oc.shape == DynamicObstaclesConfig::Shape::Box) {
      box.SetAsBox(static_cast<float>(obstacle_half), static_cast<float>(obstacle_half));
      fd.shape = &box;
    } else {
      disc.m_radius = static_cast<float>(obstacle_half);
      fd.shape = &disc;
    }
    fd.friction = 0.0f;
    fd.userData.pointer = kFirstObstacleTag + obstacles.size();
    ob.body->CreateFixture(&fd);
    ob.waypoints[0] = ob.waypoints[1] = p;
    obstacles.push_back(ob);
  }
  for (Obstacle& ob : obstacles) {
    if (oc.motion == DynamicObstaclesConfig::Motion::Bounce) {
      const double heading = motion_rng.uniform(-M_PI, M_PI);
      ob.velocity = oc.speed * Vec2(std::cos(heading), std::sin(heading));
      continue;
    }
    // A patrol needs a far end in plain sight; an obstacle without one stands still.
    for (int k = 0; k < 200; ++k) {
      const Vec2 q = geometry.center(geometry.cell(candidates[motion_rng.uniform_int(candidates.size())])) - offset;
      if ((q - ob.waypoints[0]).norm() >= 1.0 && in_sight(ob.waypoints[0], q)) {
        ob.waypoints[1] = q;
        break;
      }
    }
  }
}

void Simulation::Impl::move_obstacles() {
  const DynamicObstaclesConfig& oc = cfg.obstacles;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    Obstacle& ob = obstacles[i];
    const b2Vec2 bp = ob.body->GetPosition();
    const Vec2 c(bp.x, bp.y);
    Vec2 v = ob.velocity;
    if (oc.motion == DynamicObstaclesConfig::Motion::Bounce) {
      if (obstacle_touching[i]) {
        const b2Vec2 rp = robot->GetPosition();
        Vec2 n = c - Vec2(rp.x, rp.y);
        if (n.norm() > 1e-9) {
          n.normalize();
          if (v.dot(n) < 0.0) v -= 2.0 * v.dot(n) * n;
        }
      }
      // Nothing moves during this loop but velocities, so a test repeated for the same v gives the
      // same answer: only a reflected v is tested again.
      if (obstacle_blocked(i, c + v * dt)) {
        if (!obstacle_blocked(i, c + Vec2(-v.x(), v.y()) * dt)) {
          v.x() = -v.x();
        } else if (!obstacle_blocked(i, c + Vec2(v.x(), -v.y()) * dt)) {
          v.y() = -v.y();
        } else {
          v = -v;
        }
        ob.velocity = v;
        // Boxed in on every side: wait a step rather than pass through.
        if (obstacle_blocked(i, c + v * dt)) v.setZero();
      } else {
        ob.velocity = v;
      }
    } else {
      Vec2 to_target = ob.waypoints[ob.target] - c;
      const bool new_contact = obstacle_touching[i] && !ob.was_touching;
      if (to_target.norm() <= oc.speed * dt || new_contact) {
        ob.target = 1 - ob.target;
        to_target = ob.waypoints[ob.target] - c;
      }
      const double d = to_target.norm();
      v = d > 1e-9 ? Vec2(to_target * (std::min(oc.speed, d / dt) / d)) : Vec2(0.0, 0.0);
      if (obstacle_blocked(i, c + v * dt)) {
        ob.target = 1 - ob.target;
        v.setZero();
      }
    }
    ob.was_touching = obstacle_touching[i] != 0;
    ob.body->SetLinearVelocity(b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())));
  }
}

// Exact walk through the cells (Amanatides & Woo); walls are whole cells, so the first solid cell
// entered gives the same range as a ray against the merged boxes. Metres, map frame. The padded
// border stops every walk, so the loop needs no bounds checks.
//
// The walk visits the same cells and computes the same boundary parameters, addition for addition,
// as GridRay::advance() stepping one cell at a time with a range and a cell test before and after
// every step; it only leaves tests out where they cannot fire:
// - from a cell of clearance c, the next c - 1 cells are clear, so those steps test nothing;
// - the range test exit_t > t_max is left out there too: exit_t only grows along the walk, so if
//   it passed t_max during those steps it is still past it at the next test, which returns +inf as
//   the step-by-step walk would have, and otherwise the step-by-step walk would have gone on too.
// `budget` (an estimate of the steps left before t_max) only keeps the untested stretches from
// running far past the range on open maps; it has no effect on the result.
double Simulation::Impl::static_range(const Vec2& origin, const Vec2& dir, double max_range) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double res = geometry.resolution;
  const double px = (origin.x() - geometry.origin.x()) / res, py = (origin.y() - geometry.origin.y()) / res;
  const double fx = std::floor(px), fy = std::floor(py);
  const int w = geometry.width, h = geometry.height;
  // A sensor off the map (possible only when the outside is open) sees no static geometry.
  if (!(fx >= 0.0 && fy >= 0.0 && fx < w && fy < h)) return inf;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  const std::ptrdiff_t stride = w + 2;
  std::ptrdiff_t idx = static_cast<std::ptrdiff_t>(cy + 1) * stride + (cx + 1);
  if (walk[idx] == kWalkSolid) return 0.0;
  const GridRay ray = GridRay::in_cells(px, py, dir.x(), dir.y());
  const std::ptrdiff_t step_x = ray.step_x;
  const std::ptrdiff_t step_y = ray.step_y * stride;
  const double t_max = max_range / res;
  // GridRay::advance() adds delta * 1 to the axis it steps and delta * 0 (= +0) to the other: the
  // same values as adding delta to the one and nothing to the other, as below.
  double tx = ray.t_x, ty = ray.t_y;
  const double dx = ray.delta_x, dy = ray.delta_y;
  // (capped: a huge range_max must not overflow the conversion; the padded border ends the walk)
  std::ptrdiff_t budget = 2 + static_cast<std::ptrdiff_t>(std::min(
                                  1e15, (tx <= t_max ? (t_max - tx) / dx : 0.0) + (ty <= t_max ? (t_max - ty) / dy : 0.0)));
  std::uint8_t c = clearance[idx];  // >= 1: the start cell is clear
  while (true) {
    std::ptrdiff_t skip = std::min<std::ptrdiff_t>(c - 1, budget);
    budget -= skip + 1;
    for (; skip > 0; --skip) {
      const bool along_x = tx < ty;
      idx += along_x ? step_x : step_y;
      tx = along_x ? tx + dx : tx;
      ty = along_x ? ty : ty + dy;
    }
    const bool along_x = tx < ty;
    const double t = along_x ? tx : ty;  // exit_t()
    if (t > t_max) return inf;
    idx += along_x ? step_x : step_y;
    tx = along_x ? tx + dx : tx;
    ty = along_x ? ty : ty + dy;
    c = clearance[idx];
    if (c == 0) return walk[idx] == kWalkSolid ? t * res : inf;
  }
}

// Bit j of beam_obstacles[i]: beam i may pass the test of cast() against obstacle j. A beam
// passes it only when |across| <= obstacle_bound and along >= -obstacle_bound, that is, seen from
// an origin at distance D > 1.5 obstacle_bound from the centre, within asin(obstacle_bound / D) of
// the centre's bearing; the marked beams are those plus one beam on either side (float error in
// the angles is ~1e-15 rad, a beam is 2 pi / beams). Closer, every beam is marked. So every beam
// the test would pass is marked, and cast() runs the same tests in the same order on them.
void Simulation::Impl::mark_obstacle_beams(const Vec2& o, double yaw) {
  const int n = cfg.lidar.beams;
  beam_obstacles.assign(static_cast<std::size_t>(n), 0);
  const double increment = 2.0 * M_PI / n;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const std::uint64_t bit = std::uint64_t{1} << j;
    const b2Vec2 q = obstacles[j].body->GetPosition();
    const Vec2 rel = Vec2(q.x, q.y) - o;
    const double d = rel.norm();
    if (!(d > 1.5 * obstacle_bound)) {
      for (std::uint64_t& m : beam_obstacles) m |= bit;
      continue;
    }
    const double centre = (std::atan2(rel.y(), rel.x()) - yaw) / increment;  // in beams
    const double half = std::asin(obstacle_bound / d) / increment;
    const long lo = static_cast<long>(std::floor(centre - half)) - 1, hi = static_cast<long>(std::ceil(centre + half)) + 1;
    if (hi - lo + 1 >= n) {
      for (std::uint64_t& m : beam_obstacles) m |= bit;
      continue;
    }
    for (long k = lo; k <= hi; ++k) beam_obstacles[static_cast<std::size_t>(((k % n) + n) % n)] |= bit;
  }
}

void Simulation::Impl::cast(LaserScan& scan) {
  const LidarConfig& lc = cfg.lidar;
  scan.angle_min = 0.0;
  scan.angle_increment = 2.0 * M_PI / lc.beams;
  scan.range_min = lc.range_min;
  scan.range_max = lc.range_max;
  scan.ranges.resize(static_cast<std::size_t>(lc.beams));
  const Pose2 robot_pose = to_map(robot);
  const double c = std::cos(robot_pose.yaw), s = std::sin(robot_pose.yaw);
  const Vec2 origin = robot_pose.position() + lc.mount_x * Vec2(c, s);
  const b2Vec2 origin_b2 = to_box2d(origin);
  const double reach = lc.range_max;
  const Vec2 o(origin_b2.x, origin_b2.y);
  const bool cull = !lc.use_broadphase && !obstacles.empty() && obstacles.size() <= 64;
  if (cull) mark_obstacle_beams(o, robot_pose.yaw);
  for (int i = 0; i < lc.beams; ++i) {
    const Vec2 dir(c * beam_cos[i] - s * beam_sin[i], s * beam_cos[i] + c * beam_sin[i]);
    const b2Vec2 end(origin_b2.x + static_cast<float>(reach * dir.x()), origin_b2.y + static_cast<float>(reach * dir.y()));
    double range;
    if (lc.use_broadphase) {
      NearestHit hit;
      world.RayCast(&hit, origin_b2, end);
      range = hit.best < 1.0f ? hit.best * reach : std::numeric_limits<double>::infinity();
    } else {
      range = static_range(origin, dir, reach);
      auto test = [&](const Obstacle& ob) {
        const b2Vec2 q = ob.body->GetPosition();
        const Vec2 rel = Vec2(q.x, q.y) - o;
        const double along = rel.dot(dir);
        const double across = rel.x() * dir.y() - rel.y() * dir.x();
        if (along + obstacle_bound < 0.0 || along - obstacle_bound > range || std::abs(across) > obstacle_bound)
          return;
        b2RayCastInput in{origin_b2, end, 1.0f};
        b2RayCastOutput out;
        if (ob.body->GetFixtureList()->RayCast(&out, in, 0)) range = std::min(range, out.fraction * reach);
      };
      if (cull) {
        // The candidates in increasing index: the same tests in the same order as below.
        for (std::uint64_t m = beam_obstacles[static_cast<std::size_t>(i)]; m != 0; m &= m - 1)
          test(obstacles[static_cast<std::size_t>(__builtin_ctzll(m))]);
      } else {
        for (const Obstacle& ob : obstacles) test(ob);
      }
    }
    if (std::isfinite(range) && lc.noise_stddev > 0.0) range += lidar_rng.normal(0.0, lc.noise_stddev);
    // A dropped beam gives no reading (NaN), not "nothing within range": clearing free space along
    // it would clear through the wall it never saw.
    const bool dropped = lc.dropout > 0.0 && lidar_rng.uniform() < lc.dropout;
    const bool valid = range >= lc.range_min && range <= lc.range_max;
    scan.ranges[i] = dropped ? LaserScan::kInvalid : valid ? static_cast<float>(range) : LaserScan::kNoHit;
  }
}

Simulation::Simulation(const OccupancyGrid& ground_truth, const SimConfig& config, const Pose2& start,
                       std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  config.validate();
  Impl& m = *impl_;
  m.cfg = config;
  m.geometry = ground_truth.geometry;
  require(m.geometry.width > 0 && m.geometry.height > 0, "ground_truth.width", "> 0 cells", m.geometry.width);
  require(m.geometry.resolution > 0.0, "ground_truth.resolution", "> 0 metres", m.geometry.resolution);
  require(ground_truth.data.size() == m.geometry.size(), "ground_truth.data", "width*height values",
          static_cast<double>(ground_truth.data.size()));
  if (auto why = pose_conflict(ground_truth, start, config.robot, 0.0, config.treat_unknown_as_solid)) {
    std::ostringstream os;
    os << "start pose (" << start.x << ", " << start.y << ", " << start.yaw << ") is not free: " << *why;
    throw ParameterError("start", os.str());
  }
  m.offset = m.geometry.origin;
  m.dt = 1.0 / config.physics_hz;
  m.world.SetContactListener(&m.contacts);
  m.world.SetAllowSleeping(false);
  m.motion_rng = Rng::derive(seed, kMotionStream);
  m.lidar_rng = Rng::derive(seed, kLidarStream);
  m.odom_rng = Rng::derive(seed, kOdometryStream);
  m.loc_rng = Rng::derive(seed, kLocalizationStream);
  m.build_static(ground_truth);
  m.build_robot(start);
  Rng placement = Rng::derive(seed, kPlacementStream);
  if (config.obstacles.count > 0) m.place_obstacles(start, placement);
  m.beam_cos.resize(static_cast<std::size_t>(config.lidar.beams));
  m.beam_sin.resize(static_cast<std::size_t>(config.lidar.beams));
  for (int i = 0; i < config.lidar.beams; ++i) {
    const double a = 2.0 * M_PI * i / config.lidar.beams;
    m.beam_cos[i] = std::cos(a);
    m.beam_sin[i] = std::sin(a);
  }
  m.last_pose = m.to_map(m.robot);
  m.odom = m.last_pose;
  if (config.localization.enabled()) m.draw_loc_error(0.0);
  m.update_estimate();
  m.cast(m.periodic_scan);
  m.scan_ready = true;
  m.scans_done = 1;
  m.next_scan_step = m.scan_step(1);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::step(const Twist& requested) {
  Impl& m = *impl_;
  const RobotDescription& rc = m.cfg.robot;
  const double v_goal = std::isfinite(requested.v) ? clamp_abs(requested.v, rc.max_v) : 0.0;
  const double w_goal = std::isfinite(requested.omega) ? clamp_abs(requested.omega, rc.max_omega) : 0.0;
  m.command = ramp_towards(m.command, {v_goal, w_goal}, rc.max_accel_v * m.dt, rc.max_accel_omega * m.dt);

  // Velocity along the mid-step heading follows the arc's chord; overwriting the whole vector each
  // step also removes any sideways velocity a contact left (no lateral wheel slip).
  const double heading = m.robot->GetAngle() + 0.5 * m.command.omega * m.dt;
  m.robot->SetLinearVelocity(b2Vec2(static_cast<float>(m.command.v * std::cos(heading)),
                                    static_cast<float>(m.command.v * std::sin(heading))));
  m.robot->SetAngularVelocity(static_cast<float>(m.command.omega));
  if (!m.obstacles.empty()) m.move_obstacles();
  m.world.Step(static_cast<float>(m.dt), m.cfg.velocity_iterations, m.cfg.position_iterations);
  ++m.steps;

  const Pose2 now = m.to_map(m.robot);
  const Vec2 moved = now.position() - m.last_pose.position();
  const double turned = wrap_angle(now.yaw - m.last_pose.yaw);
  const double mid = m.last_pose.yaw + 0.5 * turned;
  const double forward = moved.x() * std::cos(mid) + moved.y() * std::sin(mid);
  m.achieved = {forward / m.dt, turned / m.dt};
  m.distance += moved.norm();
  if (m.cfg.odometry.enabled) {
    const OdometryNoiseConfig& oc = m.cfg.odometry;
    const double ds = forward + m.odom_rng.normal(0.0, oc.translation_stddev * std::sqrt(std::abs(forward)));
    const double dth = turned + m.odom_rng.normal(0.0, oc.rotation_stddev * std::sqrt(std::abs(turned)));
    const double odom_mid = m.odom.yaw + 0.5 * dth;
    m.odom.x += ds * std::cos(odom_mid);
    m.odom.y += ds * std::sin(odom_mid);
    m.odom.yaw = wrap_angle(m.odom.yaw + dth);
  } else {
    m.odom = now;
  }
  m.last_pose = now;
  if (m.cfg.localization.enabled()) m.draw_loc_error(std::exp(-m.dt / m.cfg.localization.correlation_time_s));
  m.update_estimate();

  m.scan_ready = m.steps >= m.next_scan_step;
  if (m.scan_ready) {
    m.cast(m.periodic_scan);
    ++m.scans_done;
    m.next_scan_step = m.scan_step(m.scans_done);
  }
}

bool Simulation::scan_ready() const { return impl_->scan_ready; }
const LaserScan& Simulation::last_scan() const { return impl_->periodic_scan; }
const LaserScan& Simulation::cast_scan() {
  impl_->cast(impl_->on_demand_scan);
  return impl_->on_demand_scan;
}
double Simulation::time() const { return static_cast<double>(impl_->steps) * impl_->dt; }
Pose2 Simulation::pose() const { return impl_->last_pose; }
Pose2 Simulation::sensor_pose() const {
  const Pose2 p = impl_->last_pose;
  const double m = impl_->cfg.lidar.mount_x;
  return {p.x + m * std::cos(p.yaw), p.y + m * std::sin(p.yaw), p.yaw};
}
Pose2 Simulation::odometry() const { return impl_->odom; }
Pose2 Simulation::estimated_pose() const { return impl_->estimate; }
Pose2 Simulation::estimated_sensor_pose() const {
  const Pose2 p = impl_->estimate;
  const double m = impl_->cfg.lidar.mount_x;
  return {p.x + m * std::cos(p.yaw), p.y + m * std::sin(p.yaw), p.yaw};
}
Twist Simulation::velocity() const { return impl_->achieved; }
Twist Simulation::limited_command() const { return impl_->command; }
double Simulation::distance_travelled() const { return impl_->distance; }
int Simulation::collisions() const { return impl_->contacts.static_episodes + impl_->contacts.dynamic_episodes; }
int Simulation::static_collisions() const { return impl_->contacts.static_episodes; }
int Simulation::dynamic_collisions() const { return impl_->contacts.dynamic_episodes; }
bool Simulation::in_contact() const {
  return impl_->contacts.static_touching > 0 || impl_->contacts.dynamic_touching > 0;
}
std::size_t Simulation::static_fixture_count() const { return impl_->static_fixtures; }
std::size_t Simulation::occupied_cell_count() const { return impl_->solid_cells; }
std::vector<Pose2> Simulation::dynamic_obstacle_poses() const {
  std::vector<Pose2> out;
  out.reserve(impl_->obstacles.size());
  for (const Obstacle& ob : impl_->obstacles) out.push_back(impl_->to_map(ob.body));
  return out;
}
const SimConfig& Simulation::config() const { return impl_->cfg; }

}  // namespace fhdrl
