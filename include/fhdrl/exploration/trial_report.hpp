#pragma once
/// The files a trial leaves behind: summary.json and timeline.csv.
#include <fhdrl/exploration/trial.hpp>

#include <cstdint>
#include <string>

namespace fhdrl {

/// What the run was, beside what it measured.
struct TrialInfo {
  std::string map;         ///< map file as given
  std::string selector;    ///< "fh", "nf", ...
  std::string controller;  ///< "classical" | "td3"
  std::uint64_t seed = 0;
  Pose2 start;             ///< map frame
  double wall_s = 0.0;     ///< wall-clock seconds the run took
};

/// summary.json: map, selector, controller, seed, completed, time_s, distance_m, exploration_rate,
/// collisions, goals, blacklisted, wall_s, real_time_factor and a few more (pretty-printed).
std::string summary_json(const TrialResult& result, const TrialInfo& info);
/// The same without the wall-clock fields: equal, byte for byte, for runs with the same seed.
std::string deterministic_summary_json(const TrialResult& result, const TrialInfo& info);
/// timeline.csv: t_s,distance_m,exploration_rate, one row per second of simulated time.
std::string timeline_csv(const TrialResult& result);
/// Writes DIR/summary.json and DIR/timeline.csv atomically (DIR must exist; FileError otherwise).
void write_trial_report(const std::string& dir, const TrialResult& result, const TrialInfo& info);

}  // namespace fhdrl
