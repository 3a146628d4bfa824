#pragma once
/// Recovery behaviours run when the robot is stuck (Nav2's spin, back_up and wait, and an escape
/// that plans short moves out of a wedge), and a sequence of them.
#include <fhdrl/control/collision_checker.hpp>
#include <fhdrl/control/controller.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fhdrl {

struct RecoveryOutput {
  enum class Status { Running, Done, Failed };
  Twist command;  ///< robot frame, m/s and rad/s
  Status status = Status::Running;
};

/// A behaviour starts on the first update() after construction or reset(), from that input's pose and time.
class RecoveryBehavior {
 public:
  virtual ~RecoveryBehavior();
  /// A short stable identifier: "spin", "back_up", "wait".
  virtual std::string name() const = 0;
  /// Forgets progress; the next update() starts afresh.
  virtual void reset() = 0;
  /// As reset(), but a behaviour made of stages (Fallback) starts at `stage` (the last one where
  /// there are fewer). The default is reset().
  virtual void reset_from(std::size_t stage);
  /// One control step; the command is in the robot frame (m/s, rad/s).
  virtual RecoveryOutput update(const ControlInput& in) = 0;
  /// The global plan the robot was following (map frame, metres), or an empty one; a behaviour
  /// that aims somewhere reads it. The default ignores it.
  virtual void set_path(const Path& path);
  /// Where the robot has just been (map frame, metres, oldest first, its position now last); a
  /// behaviour that drives back the way it came reads it. The default ignores it.
  virtual void set_track(const Path& track);
};

struct SpinConfig {
  double angle = M_PI / 2.0;     ///< rad to turn, signed (positive CCW); Nav2's spin_dist
  double max_angular_vel = 1.0;  ///< rad/s
  double min_angular_vel = 0.2;  ///< rad/s, so the end is reached despite the braking profile
  double angular_accel = 3.2;    ///< rad/s^2
  double tolerance = 0.02;       ///< rad
  double timeout_s = 10.0;       ///< s, then Failed
  /// The footprint the turn is checked with: Failed before a turn whose box corners would come
  /// within the contact margin of a lethal cell (Nav2's spin checks its simulated turn too).
  CollisionCheckConfig collision;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Turns in place by a given angle. The disc sweeps nothing while turning, the box's corners do: a
/// turn whose rest would bring them within the contact margin of a lethal cell fails instead.
class Spin final : public RecoveryBehavior {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit Spin(const SpinConfig& config = {});
  std::string name() const override { return "spin"; }
  void reset() override;
  RecoveryOutput update(const ControlInput& in) override;
  /// Signed angle turned so far, radians.
  double turned() const { return turned_; }

 private:
  SpinConfig config_;
  CollisionChecker checker_;
  bool started_ = false;
  double start_time_ = 0.0;
  double last_yaw_ = 0.0;
  double turned_ = 0.0;
};

struct BackUpConfig {
  double distance = 0.15;      ///< m to reverse
  double speed = 0.05;         ///< m/s, magnitude
  double linear_accel = 2.5;   ///< m/s^2
  double tolerance = 0.005;    ///< m
  double timeout_s = 10.0;     ///< s, then Failed
  double scan_margin = 0.05;   ///< m beyond the remaining distance that the lidar must see clear behind
  CollisionCheckConfig collision;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Reverses straight for a distance. Every step checks the rest of the way behind on the costmap
/// (footprint disc) and in the scan; when either is blocked it stops and reports Failed.
class BackUp final : public RecoveryBehavior {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit BackUp(const BackUpConfig& config = {});
  std::string name() const override { return "back_up"; }
  void reset() override;
  RecoveryOutput update(const ControlInput& in) override;

 private:
  BackUpConfig config_;
  CollisionChecker checker_;
  bool started_ = false;
  double start_time_ = 0.0;
  Vec2 start_position_{0.0, 0.0};
};

struct WaitConfig {
  double duration_s = 5.0;  ///< s

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Holds still for a duration (a dynamic obstacle may move away).
class Wait final : public RecoveryBehavior {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit Wait(const WaitConfig& config = {});
  std::string name() const override { return "wait"; }
  /// The next update() starts a new wait.
  void reset() override { started_ = false; }
  RecoveryOutput update(const ControlInput& in) override;

 private:
  WaitConfig config_;
  bool started_ = false;
  double start_time_ = 0.0;
};

struct EscapeConfig {
  double step = 0.05;             ///< m, one straight move (forward or back) of the search
  double turn = 0.2;              ///< rad, one turn in place of the search
  double search_radius = 0.5;     ///< m from the start that the search may take the robot's centre
  int max_expansions = 5000;      ///< poses the search expands before it gives up
  /// Where the search above finds no way, it is repeated with these finer moves: a box that entered
  /// a gap between specks 0.45 m apart askew (willow_full) gets out only with them (with 5 cm and
  /// 0.2 rad, not even within 1 m and 60 000 expansions). The coarse search comes first because its
  /// moves are fewer and longer, and it is what has been driving the robots out everywhere else.
  double fine_step = 0.025;       ///< m
  double fine_turn = 0.1;         ///< rad
  int fine_max_expansions = 40000;
  double progress = 0.25;         ///< m further along the path that the escape must get the robot
  double lookahead = 0.5;         ///< m along the path beyond the robot to the point it must face
  double align_tolerance = 0.35;  ///< rad of heading error that counts as facing that point
  double speed = 0.05;            ///< m/s of a straight move, magnitude
  double angular_speed = 0.5;     ///< rad/s of a turn, magnitude
  double linear_accel = 2.5;      ///< m/s^2
  double angular_accel = 3.2;     ///< rad/s^2
  int max_searches = 3;           ///< searches (the first and re-searches after a blocked move)
  double timeout_s = 60.0;        ///< s, then Failed
  CollisionCheckConfig collision;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// One move of an escape, robot frame: a straight drive (distance, metres, negative backwards) or a
/// turn in place (angle, radians, positive CCW); the other field is 0.
struct EscapeMove {
  double distance = 0.0;
  double angle = 0.0;
};

/// Gets the robot out of a wedge: a pose where its box can drive but not turn, or where the path
/// follower's next arc is blocked and it faces the path too well to spin, so that neither the
/// controller, back_up nor spin moves it. Searches (A*, on the costmap, with the controllers' own
/// footprint checks) for the fewest short moves, straight steps forward or back and turns either
/// way within search_radius, to a pose `progress` metres further along the path that faces the
/// point `lookahead` metres beyond it (within align_tolerance), or without a path, to a pose
/// from which the box may turn all the way round; then drives them slowly. Where no such pose is
/// found, the search is repeated with finer moves (fine_step, fine_turn), and where that fails too
/// and there is a path, both are tried once more for a pose from which the box may turn all the way
/// round. A move found blocked on the way starts a new search from where the robot is, with the
/// moves and the kind of pose that found the way. Done at once when the start already qualifies;
/// Failed when no such pose is found.
class Escape final : public RecoveryBehavior {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit Escape(const EscapeConfig& config = {});
  std::string name() const override { return "escape"; }
  void reset() override;
  void set_path(const Path& path) override { path_ = path; }
  RecoveryOutput update(const ControlInput& in) override;
  /// The moves of the last search, consecutive steps of one kind merged, in order.
  const std::vector<EscapeMove>& moves() const { return moves_; }

 private:
  /// One search with the moves of `moves` (config_ or fine_), for progress along path_ or, with
  /// turn_clear_, for a pose where a whole turn is clear.
  bool search(const Costmap& costmap, const Pose2& start, const EscapeConfig& moves);
  /// The first search: coarse, then fine; for the path, then for a turn. Leaves fine_moves_ and
  /// turn_clear_ at what found the way.
  bool first_search(const Costmap& costmap, const Pose2& start);
  void begin_move(const Pose2& pose);

  EscapeConfig config_;
  EscapeConfig fine_;        ///< config_ with the fine moves
  bool fine_moves_ = false;  ///< the search that found the way used fine_
  bool turn_clear_ = false;
  CollisionChecker checker_;
  Path path_;
  std::vector<EscapeMove> moves_;
  std::size_t next_ = 0;  ///< index of the move being driven
  bool started_ = false;
  int searches_ = 0;
  double start_time_ = 0.0;
  Pose2 move_start_;
  double last_yaw_ = 0.0;
  double turned_ = 0.0;
};

struct RetraceConfig {
  double distance = 1.0;         ///< m of the recorded track to drive back along
  double speed = 0.05;           ///< m/s of the reversing, magnitude
  double lookahead = 0.15;       ///< m along the track behind the robot to the point it steers its back to
  double heading_gain = 1.5;     ///< rad/s of turn per rad of error between its back and that point
  double max_angular_vel = 0.4;  ///< rad/s
  double max_heading_error = 0.6;  ///< rad: beyond it the track cannot be reversed along (Failed)
  double tolerance = 0.03;       ///< m from the end of the way back that counts as there
  double linear_accel = 2.5;     ///< m/s^2
  double angular_accel = 3.2;    ///< rad/s^2
  double timeout_s = 60.0;       ///< s, then Failed
  CollisionCheckConfig collision;

  /// Throws ParameterError naming the field and the bad value.
  void validate() const;
};

/// Drives backwards along the track the robot came by (set_track), up to `distance` metres of it:
/// the way in was clear for the box, so the way back is, where the map has not changed. For a
/// wedge that the escape's search cannot leave (a box among specks it entered driving forward, with
/// no room to turn): its back steers to the point `lookahead` behind it on the track. Failed at once
/// without a track of at least 0.1 m, when its back would have to turn more than max_heading_error
/// to follow it, or when a command's next half second collides on the costmap.
class Retrace final : public RecoveryBehavior {
 public:
  /// Throws ParameterError if the config is invalid.
  explicit Retrace(const RetraceConfig& config = {});
  std::string name() const override { return "retrace"; }
  void reset() override;
  void set_track(const Path& track) override { track_ = track; }
  RecoveryOutput update(const ControlInput& in) override;

 private:
  RetraceConfig config_;
  CollisionChecker checker_;
  Path track_;
  Path way_back_;          ///< the track's last `distance` metres, newest first
  std::size_t next_ = 0;   ///< index in way_back_ of the next point not yet passed
  bool started_ = false;
  double start_time_ = 0.0;
};

/// Runs behaviours in order until one ends Done (then Done); Failed once every one has failed.
/// Plans and tracks go to all of them.
class Fallback final : public RecoveryBehavior {
 public:
  /// Throws ParameterError on an empty list or a null behaviour.
  explicit Fallback(std::vector<std::unique_ptr<RecoveryBehavior>> behaviours);
  /// The name of the behaviour now running ("escape", "retrace"; the last one's once all ended).
  std::string name() const override;
  void reset() override;
  /// Starts at behaviour `stage` (the last one where there are fewer), skipping those before it.
  void reset_from(std::size_t stage) override;
  void set_path(const Path& path) override;
  void set_track(const Path& track) override;
  RecoveryOutput update(const ControlInput& in) override;
  /// Index of the behaviour now running (== the count once ended).
  std::size_t current() const { return current_; }

 private:
  std::vector<std::unique_ptr<RecoveryBehavior>> behaviours_;
  std::size_t current_ = 0;
};

/// Runs behaviours in order. A behaviour that fails is recorded and the next one starts; the
/// sequence is Done once every behaviour has ended. It never reports Failed itself: the caller
/// reads outcomes() (e.g. to blacklist the goal when nothing helped).
class RecoverySequence {
 public:
  /// Takes ownership of the behaviours, run in the given order, and of an optional last resort:
  /// one more behaviour, run after them only when none of them moved the robot (it stands within
  /// 1 cm and 0.05 rad of where the sequence started). Throws ParameterError on a null behaviour.
  explicit RecoverySequence(std::vector<std::unique_ptr<RecoveryBehavior>> behaviours,
                            std::unique_ptr<RecoveryBehavior> last_resort = nullptr);

  /// Restarts from the first behaviour.
  void reset();
  /// Restarts with the last resort alone, the behaviours skipped (as reset() where there is none):
  /// for a stall where they have already been tried and left the robot where it was. A last resort
  /// made of stages (Fallback: escape, then retrace) starts at `stage`.
  void reset_to_last_resort(std::size_t stage = 0);
  /// Hands the plan (map frame, metres; empty for none) to every behaviour.
  void set_path(const Path& path);
  /// Hands the track the robot came by (map frame, metres, oldest first) to every behaviour.
  void set_track(const Path& track);
  /// One control step (robot-frame command, m/s and rad/s); status Running or Done.
  RecoveryOutput update(const ControlInput& in);

  /// Index of the behaviour now running (== size() while the last resort runs and once Done).
  std::size_t current() const { return current_; }
  /// Number of behaviours, the last resort not counted.
  std::size_t size() const { return behaviours_.size(); }
  /// Name of the running behaviour (the last resort's while it runs), or "" once Done.
  std::string current_name() const;
  /// How each finished behaviour ended, in order; the last resort's last when it ran.
  const std::vector<RecoveryOutput::Status>& outcomes() const { return outcomes_; }

 private:
  enum class LastResort { Pending, Running, Ended, Skipped };

  std::vector<std::unique_ptr<RecoveryBehavior>> behaviours_;
  std::unique_ptr<RecoveryBehavior> last_resort_;
  std::vector<RecoveryOutput::Status> outcomes_;
  std::size_t current_ = 0;
  bool started_ = false;
  Pose2 start_pose_;
  LastResort last_resort_state_ = LastResort::Pending;
};

/// The usual order: wait, then back up, then spin; escape as the last resort, when none of them
/// moved the robot (left out when `escape` is empty), and where the escape fails, retrace (left out
/// when `retrace` is empty; alone as the last resort without an escape).
RecoverySequence make_default_recovery(const WaitConfig& wait = {}, const BackUpConfig& back_up = {},
                                       const SpinConfig& spin = {},
                                       const std::optional<EscapeConfig>& escape = EscapeConfig{},
                                       const std::optional<RetraceConfig>& retrace = std::nullopt);

}  // namespace fhdrl
