#include <fhdrl/exploration/trial_report.hpp>
#include <fhdrl/io/atomic_file.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>

namespace fhdrl {
namespace {

nlohmann::ordered_json xy(const Vec2& p) { return {p.x(), p.y()}; }

constexpr std::size_t kListedMissedPatches = 20;  ///< summary.json lists the largest ones

nlohmann::ordered_json why_it_ended(const TrialResult& r) {
  nlohmann::ordered_json why;
  why["explanation"] = r.end_explanation;
  std::map<std::string, int> by_fate;
  nlohmann::ordered_json frontiers = nlohmann::ordered_json::array();
  for (const RemainingFrontier& f : r.remaining_frontiers) {
    ++by_fate[to_string(f.fate)];
    nlohmann::ordered_json e;
    e["fate"] = to_string(f.fate);
    e["centroid"] = xy(f.centroid);
    e["goal"] = f.goal ? xy(*f.goal) : nlohmann::ordered_json();
    e["length_m"] = f.length_m;
    e["cells"] = f.cells;
    frontiers.push_back(e);
  }
  nlohmann::ordered_json counts = nlohmann::ordered_json::object();
  for (const auto& [fate, n] : by_fate) counts[fate] = n;
  why["remaining_frontiers_by_fate"] = counts;
  why["remaining_frontiers"] = frontiers;
  nlohmann::ordered_json give_ups = nlohmann::ordered_json::array();
  for (const GiveUpEvent& g : r.give_ups)
    give_ups.push_back({{"t_s", g.t_s},
                        {"goal", xy(g.goal)},
                        {"robot", xy(g.robot)},
                        {"reason", to_string(g.reason)},
                        {"delayed_by_moving_obstacle", g.delayed}});
  why["given_up"] = give_ups;
  nlohmann::ordered_json recoveries = nlohmann::ordered_json::array();
  for (const RecoveryEvent& e : r.recovery_events)
    recoveries.push_back(
        {{"t_s", e.t_s},
         {"robot", xy(e.robot)},
         {"trigger", e.start_blocked ? "start_blocked" : "no_progress"},
         {"straight_to", e.straight_to}});
  why["recoveries"] = recoveries;
  // Where the explorable area not known free lies: the totals and the largest patches.
  const MissedTotals missed = missed_totals(r.missed_patches);
  nlohmann::ordered_json largest = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.missed_patches.size() && i < kListedMissedPatches; ++i) {
    const MissedPatch& p = r.missed_patches[i];
    largest.push_back(
        {{"centroid", xy(p.centroid)}, {"area_m2", p.area_m2}, {"cells", p.cells}, {"marked_occupied", p.marked_occupied}});
  }
  why["missed_explorable"] = {{"area_m2", missed.area_m2},
                              {"unknown_m2", missed.unknown_m2},
                              {"marked_occupied_m2", missed.marked_occupied_m2},
                              {"patches", r.missed_patches.size()},
                              {"largest", largest}};
  why["moving_obstacles"] = {{"marks_taken_back", r.moving_marks_taken_back},
                             {"waited_s", r.moving_obstacle_wait_s},
                             {"shield_interventions", r.shield_interventions},
                             {"make_room_moves", r.make_room_moves}};
  // Control periods the loop braked because the command's stop would have touched a wall.
  why["stopping_guard_interventions"] = r.stopping_guard_interventions;
  return why;
}

nlohmann::ordered_json deterministic_fields(const TrialResult& r, const TrialInfo& info) {
  nlohmann::ordered_json j;
  j["map"] = info.map;
  j["selector"] = info.selector;
  j["controller"] = info.controller;
  j["seed"] = info.seed;
  j["start"] = {info.start.x, info.start.y, info.start.yaw};
  j["completed"] = r.completed;
  j["end_reason"] = to_string(r.end_reason);
  j["time_s"] = r.time_s;
  j["distance_m"] = r.distance_m;
  j["exploration_rate"] = r.exploration_rate;
  j["collisions"] = r.collisions;
  j["goals"] = r.goals;
  j["blacklisted"] = r.blacklisted;
  j["recoveries"] = r.recoveries;
  j["replans"] = r.replans;
  j["selections"] = r.selections;
  j["explorable_area_m2"] = r.explorable_area_m2;
  j["time_limit_s"] = r.time_limit_s;
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const CollisionEvent& e : r.collision_events)
    events.push_back({{"t_s", e.t_s}, {"x", e.pose.x}, {"y", e.pose.y}, {"yaw", e.pose.yaw},
                      {"with", e.dynamic ? "dynamic" : "static"}, {"robot_speed_toward", e.robot_speed_toward}});
  j["collision_events"] = events;
  const MapAccuracy& m = r.map_accuracy;
  j["map_accuracy"] = {{"agreement_pct", m.agreement_pct},
                       {"free_agreement_pct", m.free_agreement_pct},
                       {"occupied_agreement_pct", m.occupied_agreement_pct},
                       {"known_cells", m.known_cells},
                       {"compared_cells", m.compared_cells},
                       {"agreeing_cells", m.agreeing_cells}};
  const LocalizationStats& l = r.localization;
  j["localization_error"] = {{"mean_xy_m", l.mean_xy_m},
                             {"max_xy_m", l.max_xy_m},
                             {"mean_yaw_rad", l.mean_yaw_rad},
                             {"max_yaw_rad", l.max_yaw_rad},
                             {"samples", l.samples}};
  j["why_it_ended"] = why_it_ended(r);
  j["return_home"] = {{"attempted", r.return_home.attempted},
                      {"reached", r.return_home.reached},
                      {"time_s", r.return_home.time_s},
                      {"distance_m", r.return_home.distance_m}};
  return j;
}

}  // namespace

std::string deterministic_summary_json(const TrialResult& result, const TrialInfo& info) {
  return deterministic_fields(result, info).dump(2) + "\n";
}

std::string summary_json(const TrialResult& result, const TrialInfo& info) {
  nlohmann::ordered_json j = deterministic_fields(result, info);
  j["wall_s"] = info.wall_s;
  j["real_time_factor"] = info.wall_s > 0.0 ? result.time_s / info.wall_s : 0.0;
  return j.dump(2) + "\n";
}

std::string timeline_csv(const TrialResult& result) {
  std::string out = "t_s,distance_m,exploration_rate\n";
  char line[96];
  for (const TimelineSample& s : result.timeline) {
    std::snprintf(line, sizeof line, "%.2f,%.4f,%.4f\n", s.t_s, s.distance_m, s.exploration_rate);
    out += line;
  }
  return out;
}

void write_trial_report(const std::string& dir, const TrialResult& result, const TrialInfo& info) {
  write_file_atomically(dir + "/summary.json", summary_json(result, info));
  write_file_atomically(dir + "/timeline.csv", timeline_csv(result));
}

}  // namespace fhdrl
