// The traffic result file.
#include "safeset/formats/traffic_result.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <map>

#include "safeset/core/error.hpp"
#include "safeset/formats/version.hpp"

namespace safeset {

namespace {

using nlohmann::json;
using traffic::OccupancyModelKind;

double us(double seconds) { return seconds * 1e6; }

json modelsToJson(const std::vector<OccupancyModelKind>& models) {
  json out = json::array();
  for (const OccupancyModelKind m : models) out.push_back(traffic::modelName(m));
  return out;
}

json pointsToJson(const std::vector<traffic::Point>& points) {
  json out = json::array();
  for (const traffic::Point& p : points) out.push_back(json::array({p.x(), p.y()}));
  return out;
}

json polygonsToJson(const std::vector<traffic::Polygon>& polygons) {
  json out = json::array();
  for (const traffic::Polygon& p : polygons) out.push_back(pointsToJson(p.vertices));
  return out;
}

json occupancyToJson(const traffic::OccupancyVector& occupancy) {
  json out = json::array();
  for (const traffic::OccupancySet& o : occupancy) {
    out.push_back({{"whole_plane", o.whole_plane}, {"parts", polygonsToJson(o.parts)}});
  }
  return out;
}

/// What the figure of step `s` needs besides the lanelets: the bodies of the obstacles recorded
/// at t_k (static and dynamic, in the scenario's order) and the ego body at t_k.
void addFigureData(json& step, const traffic::StepVerification& s, const TrafficJobResult& result) {
  step["ego_occupancy"] = polygonsToJson(s.ego);
  json bodies = json::array();
  for (const traffic::Obstacle& o : result.scenario.obstacles) {
    const auto state = o.stateAt(s.time_step);
    if (!state) continue;
    bodies.push_back({{"id", o.id},
                      {"position", json::array({state->position.x(), state->position.y()})},
                      {"parts", polygonsToJson(traffic::obstacleBody(o, *state))}});
  }
  step["obstacle_bodies"] = std::move(bodies);
  if (result.trajectory) {
    const traffic::EgoTrajectory& tr = *result.trajectory;
    const traffic::TrajectorySample e = tr.at(std::clamp(s.t, tr.startTime(), tr.endTime()));
    step["ego_body"] =
        pointsToJson(traffic::orientedRectangle(e.position, result.ego.length, result.ego.width, e.theta).vertices);
  } else {
    step["ego_body"] = nullptr;
  }
}

json verificationToJson(const traffic::ScenarioVerification& v, const TrafficJobResult& result, bool figure_data) {
  json steps = json::array();
  int safe = 0, discarded = 0;
  double verdict = 0.0, total = 0.0;
  std::map<int, std::pair<double, double>> per_participant;
  for (const traffic::StepVerification& s : v.steps) {
    json participants = json::array();
    for (const traffic::ParticipantVerdict& p : s.participants) {
      json entry = {{"id", p.participant_id},
                              {"verdict", p.collision ? "unsafe" : "safe"},
                              {"first_colliding_interval", p.collision ? json(p.first_colliding_interval) : json(nullptr)},
                              {"deadline_reached", p.deadline_reached},
                              {"discarded", p.discarded},
                              {"parameters_changed", p.parameters_changed},
                              {"models_used", p.models_used},
                              {"models_refined", p.models_refined},
                              {"collision_checks", p.collision_checks},
                              {"verdict_us", us(p.verdict_seconds)},
                              {"total_us", us(p.total_seconds)}};
      if (figure_data) entry["occupancy"] = occupancyToJson(p.occupancy);
      participants.push_back(std::move(entry));
      per_participant[p.participant_id].first += p.verdict_seconds;
      per_participant[p.participant_id].second += p.total_seconds;
    }
    json step = {{"k", s.k},
                     {"time_step", s.time_step},
                     {"t", s.t},
                     {"verdict", s.safe ? "safe" : "unsafe"},
                     {"first_colliding_interval", s.safe ? json(nullptr) : json(s.first_colliding_interval)},
                     {"colliding_participant", s.safe ? json(nullptr) : json(s.colliding_participant)},
                     {"verdict_us", us(s.verdict_seconds)},
                     {"total_us", us(s.total_seconds)},
                     {"ego_us", us(s.ego_seconds)},
                     {"discarded_participants", s.discarded_participants},
                     {"broad_phase_us", us(s.broad_phase_seconds)},
                     {"static_collisions", s.static_collisions},
                     {"participants", std::move(participants)}};
    if (figure_data) addFigureData(step, s, result);
    steps.push_back(std::move(step));
    safe += s.safe ? 1 : 0;
    discarded += s.discarded_participants;
    verdict += s.verdict_seconds;
    total += s.total_seconds;
  }
  json per = json::object();
  for (const auto& [id, t] : per_participant) {
    per[std::to_string(id)] = {{"verdict_us", us(t.first)}, {"total_us", us(t.second)}};
  }
  const double n = std::max<double>(1.0, static_cast<double>(v.steps.size()));
  return {{"steps", std::move(steps)},
          {"totals",
           {{"safe_steps", safe},
            {"unsafe_steps", static_cast<int>(v.steps.size()) - safe},
            {"discarded_participant_steps", discarded},
            {"verdict_us", us(verdict)},
            {"total_us", us(total)},
            {"mean_verdict_us_per_step", us(verdict) / n},
            {"mean_total_us_per_step", us(total) / n},
            {"participants", std::move(per)}}}};
}

json ratio(double numerator, double denominator) {
  return denominator > 0.0 ? json(numerator / denominator) : json(nullptr);
}

json comparisonToJson(const traffic::ScenarioVerification& traditional, const traffic::ScenarioVerification& anytime) {
  json disagreeing = json::array();
  int compared = 0;
  const std::size_t n = std::min(traditional.steps.size(), anytime.steps.size());
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = anytime.steps[k];
    const bool finished = std::none_of(a.participants.begin(), a.participants.end(),
                                       [](const traffic::ParticipantVerdict& p) { return p.deadline_reached; });
    if (!finished) continue;
    ++compared;
    if (a.safe != traditional.steps[k].safe) disagreeing.push_back(static_cast<int>(k));
  }
  const std::size_t first = n > 1 ? 1 : 0;
  double trad_verdict = 0.0, any_verdict = 0.0, trad_total = 0.0, any_total = 0.0;
  std::map<int, std::array<double, 3>> per;  // traditional, anytime verdict, anytime total
  for (std::size_t k = first; k < n; ++k) {
    for (const auto& p : traditional.steps[k].participants) per[p.participant_id][0] += p.total_seconds;
    for (const auto& p : anytime.steps[k].participants) {
      per[p.participant_id][1] += p.verdict_seconds;
      per[p.participant_id][2] += p.total_seconds;
    }
    trad_verdict += traditional.steps[k].verdict_seconds;
    trad_total += traditional.steps[k].total_seconds;
    any_verdict += anytime.steps[k].verdict_seconds;
    any_total += anytime.steps[k].total_seconds;
  }
  json speedup_participants = json::object(), speedup_refined_participants = json::object();
  for (const auto& [id, t] : per) {
    speedup_participants[std::to_string(id)] = ratio(t[0], t[1]);
    speedup_refined_participants[std::to_string(id)] = ratio(t[0], t[2]);
  }
  return {{"verdicts_agree", disagreeing.empty()},
          {"compared_steps", compared},
          {"disagreeing_steps", std::move(disagreeing)},
          {"speedup_steps", n == 0 ? json::array() : json::array({first, n - 1})},
          {"speedup", {{"overall", ratio(trad_verdict, any_verdict)}, {"participants", std::move(speedup_participants)}}},
          {"speedup_with_refinement",
           {{"overall", ratio(trad_total, any_total)}, {"participants", std::move(speedup_refined_participants)}}}};
}

}  // namespace

std::vector<OccupancyModelKind> trafficModels(const std::vector<OccupancyModelKind>& models,
                                              traffic::VerificationAlgorithm algorithm) {
  return models.empty() ? traffic::defaultModels(algorithm) : models;
}

std::string trafficAlgorithmName(TrafficAlgorithm algorithm) {
  switch (algorithm) {
    case TrafficAlgorithm::Anytime: return "anytime";
    case TrafficAlgorithm::Traditional: return "traditional";
    case TrafficAlgorithm::Both: return "both";
  }
  return "anytime";
}

TrafficAlgorithm parseTrafficAlgorithm(const std::string& name) {
  if (name == "anytime") return TrafficAlgorithm::Anytime;
  if (name == "traditional") return TrafficAlgorithm::Traditional;
  if (name == "both") return TrafficAlgorithm::Both;
  throw Error(ErrorCode::InvalidInput, "--algorithm: '" + name + "' is not one of anytime, traditional, both");
}

std::string trafficFigureDataName(TrafficFigureData data) { return data == TrafficFigureData::None ? "none" : "all"; }

TrafficFigureData parseTrafficFigureData(const std::string& name) {
  if (name == "all") return TrafficFigureData::All;
  if (name == "none") return TrafficFigureData::None;
  throw Error(ErrorCode::InvalidInput, "--figure-data: '" + name + "' is not one of all, none");
}

json errorToJson(const traffic::MeasurementError& e) {
  return {{"position", e.position}, {"heading", e.heading}, {"speed", e.speed}};
}

json measurementErrorToJson(const TrafficJobOptions& options, const TrafficJobResult& result) {
  json j = errorToJson(result.measurement_error);
  j["source"] = result.measurement_error_source;
  json per = json::object();
  for (const auto& [id, e] : options.participant_measurement_errors) per[std::to_string(id)] = errorToJson(e);
  j["participants"] = std::move(per);
  j["unsafe_from_start"] = result.unsafe_from_start_by_measurement_error;
  return j;
}

json trafficResultToJson(const TrafficJobOptions& options, const TrafficJobResult& result) {
  json j;
  j["safeset_version"] = safesetVersion();
  j["command"] = "traffic";
  j["scenario"] = {{"path", options.scenario_path},
                   {"benchmark_id", result.scenario.benchmark_id},
                   {"version", result.scenario.version},
                   {"dt", result.scenario.dt}};
  j["planning_problem"] = result.problem != nullptr ? json(result.problem->id) : json(nullptr);
  j["options"] = {
      {"steps", options.steps},
      {"horizon", options.horizon},
      {"algorithm", trafficAlgorithmName(options.algorithm)},
      {"deadline_ms", options.deadline_ms ? json(*options.deadline_ms) : json(nullptr)},
      {"refine", options.refine},
      {"parallel", options.parallel},
      {"broad_phase", options.broad_phase},
      {"measurement_error", measurementErrorToJson(options, result)},
      {"figure_data", trafficFigureDataName(options.figure_data)},
      {"models",
       {{"anytime", modelsToJson(trafficModels(options.anytime_models, traffic::VerificationAlgorithm::Anytime))},
        {"traditional",
         modelsToJson(trafficModels(options.traditional_models, traffic::VerificationAlgorithm::Traditional))}}},
      {"ego",
       {{"length", options.ego.length}, {"width", options.ego.width}, {"tracking_margin", options.ego.tracking_margin}}}};
  if (result.trajectory) {
    const std::string source = options.trajectory ? "array" : (options.trajectory_path.empty() ? "planner" : options.trajectory_path);
    json t = {{"source", source},
              {"samples", result.trajectory->samples().size()},
              {"start_t", result.trajectory->startTime()},
              {"end_t", result.trajectory->endTime()}};
    if (result.route) {
      t["route"] = result.route->lanelet_ids;
      t["lane_changes"] = result.route->lane_change;
    }
    j["trajectory"] = std::move(t);
  }
  const traffic::ScenarioVerification* any_result = result.anytime ? &*result.anytime : (result.traditional ? &*result.traditional : nullptr);
  j["participants"] = any_result ? json(any_result->participant_ids) : json::array();
  j["static_obstacles"] = any_result ? json(any_result->static_obstacle_ids) : json::array();
  const bool figure_data = options.figure_data == TrafficFigureData::All;
  if (result.traditional) j["traditional"] = verificationToJson(*result.traditional, result, figure_data);
  if (result.anytime) j["anytime"] = verificationToJson(*result.anytime, result, figure_data);
  if (result.traditional && result.anytime) j["comparison"] = comparisonToJson(*result.traditional, *result.anytime);
  j["timing"] = {{"read_s", result.read_seconds}, {"plan_s", result.plan_seconds}, {"total_s", result.total_seconds}};
  return j;
}

}  // namespace safeset
