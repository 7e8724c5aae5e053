#include "safeset/io/traffic_job.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "safeset/core/error.hpp"
#include "safeset/io/svg_canvas.hpp"
#include "safeset/io/version.hpp"
#include "safeset/traffic/commonroad_reader.hpp"
#include "safeset/traffic/lane.hpp"

namespace safeset {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
using traffic::OccupancyModelKind;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double us(double seconds) { return seconds * 1e6; }

json modelsToJson(const std::vector<OccupancyModelKind>& models) {
  json out = json::array();
  for (const OccupancyModelKind m : models) out.push_back(traffic::modelName(m));
  return out;
}

std::vector<OccupancyModelKind> resolvedModels(const std::vector<OccupancyModelKind>& models,
                                               traffic::VerificationAlgorithm algorithm) {
  return models.empty() ? traffic::defaultModels(algorithm) : models;
}

json verificationToJson(const traffic::ScenarioVerification& v) {
  json steps = json::array();
  int safe = 0;
  double verdict = 0.0, total = 0.0;
  std::map<int, std::pair<double, double>> per_participant;
  for (const traffic::StepVerification& s : v.steps) {
    json participants = json::array();
    for (const traffic::ParticipantVerdict& p : s.participants) {
      participants.push_back({{"id", p.participant_id},
                              {"verdict", p.collision ? "unsafe" : "safe"},
                              {"first_colliding_interval", p.collision ? json(p.first_colliding_interval) : json(nullptr)},
                              {"deadline_reached", p.deadline_reached},
                              {"parameters_changed", p.parameters_changed},
                              {"models_used", p.models_used},
                              {"models_refined", p.models_refined},
                              {"collision_checks", p.collision_checks},
                              {"verdict_us", us(p.verdict_seconds)},
                              {"total_us", us(p.total_seconds)}});
      per_participant[p.participant_id].first += p.verdict_seconds;
      per_participant[p.participant_id].second += p.total_seconds;
    }
    steps.push_back({{"k", s.k},
                     {"time_step", s.time_step},
                     {"t", s.t},
                     {"verdict", s.safe ? "safe" : "unsafe"},
                     {"first_colliding_interval", s.safe ? json(nullptr) : json(s.first_colliding_interval)},
                     {"colliding_participant", s.safe ? json(nullptr) : json(s.colliding_participant)},
                     {"verdict_us", us(s.verdict_seconds)},
                     {"total_us", us(s.total_seconds)},
                     {"ego_us", us(s.ego_seconds)},
                     {"static_collisions", s.static_collisions},
                     {"participants", std::move(participants)}});
    safe += s.safe ? 1 : 0;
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

traffic::ScenarioVerificationOptions verificationOptions(const TrafficJobOptions& options, const TrafficJobResult& result,
                                                          traffic::VerificationAlgorithm algorithm) {
  traffic::ScenarioVerificationOptions v;
  v.algorithm = algorithm;
  v.first_time_step = result.problem->initial.time_step;
  v.steps = options.steps;
  v.horizon = options.horizon;
  v.models = resolvedModels(
      algorithm == traffic::VerificationAlgorithm::Anytime ? options.anytime_models : options.traditional_models,
      algorithm);
  v.constraints = options.constraints;
  v.ego = options.ego;
  if (options.deadline_ms) {
    v.budget = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double, std::milli>(*options.deadline_ms));
  }
  v.refine = options.refine;
  v.parallel = options.parallel;
  return v;
}

std::vector<Point2> toPoints(const std::vector<traffic::Point>& points) {
  std::vector<Point2> out;
  out.reserve(points.size());
  for (const traffic::Point& p : points) out.push_back({p.x(), p.y()});
  return out;
}

void includeBox(WorldBox& box, const std::vector<traffic::Point>& points) {
  for (const traffic::Point& p : points) box.include(Point2{p.x(), p.y()});
}

}  // namespace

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

std::vector<OccupancyModelKind> parseModelList(const std::string& list, const std::string& option) {
  std::vector<OccupancyModelKind> models;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    OccupancyModelKind kind{};
    if (name == "M1") {
      kind = OccupancyModelKind::InfiniteAcceleration;
    } else if (name == "M2") {
      kind = OccupancyModelKind::AccelerationBased;
    } else if (name == "M3") {
      kind = OccupancyModelKind::LaneFollowing;
    } else {
      throw Error(ErrorCode::InvalidInput, option + ": '" + name + "' is not one of M1, M2, M3 (list: '" + list + "')");
    }
    require(std::find(models.begin(), models.end(), kind) == models.end(),
            option + ": '" + name + "' is listed twice (list: '" + list + "')");
    models.push_back(kind);
  }
  require(!models.empty(), option + ": the list is empty");
  return models;
}

TrafficJobResult runTrafficJob(const TrafficJobOptions& options) {
  require(options.steps >= 1 && options.steps <= kMaxTrafficSteps,
          "--steps: must be in [1, " + std::to_string(kMaxTrafficSteps) + "]");
  require(options.horizon >= 1 && options.horizon <= kMaxTrafficHorizon,
          "--horizon: must be in [1, " + std::to_string(kMaxTrafficHorizon) + "]");
  require(!options.deadline_ms || (std::isfinite(*options.deadline_ms) && *options.deadline_ms >= 0.0 &&
                                   *options.deadline_ms <= 1e9),
          "--deadline-ms: must be a finite number >= 0");
  const auto start = Clock::now();
  TrafficJobResult result;
  result.ego = options.ego;
  result.scenario = traffic::readCommonRoad(options.scenario_path);
  require(!result.scenario.planning_problems.empty(), options.scenario_path + ": the scenario has no planning problem");
  if (options.planning_problem_id < 0) {
    result.problem = &result.scenario.planning_problems.front();
  } else {
    for (const traffic::PlanningProblem& p : result.scenario.planning_problems) {
      if (p.id == options.planning_problem_id) result.problem = &p;
    }
    require(result.problem != nullptr, "--planning-problem: " + options.scenario_path + " has no planning problem " +
                                           std::to_string(options.planning_problem_id));
  }
  result.read_seconds = secondsSince(start);

  const auto plan_start = Clock::now();
  if (options.trajectory_path.empty()) {
    result.route = traffic::planLaneletRoute(result.scenario, *result.problem, options.planner);
    result.trajectory =
        traffic::planCenterLineTrajectory(result.scenario, *result.problem, options.steps, options.horizon, options.planner);
  } else {
    result.trajectory = traffic::readTrajectoryCsv(options.trajectory_path);
  }
  result.plan_seconds = secondsSince(plan_start);

  if (options.algorithm != TrafficAlgorithm::Anytime) {
    result.traditional = traffic::verifyScenario(
        result.scenario, *result.trajectory,
        verificationOptions(options, result, traffic::VerificationAlgorithm::Traditional));
  }
  if (options.algorithm != TrafficAlgorithm::Traditional) {
    result.anytime = traffic::verifyScenario(result.scenario, *result.trajectory,
                                             verificationOptions(options, result, traffic::VerificationAlgorithm::Anytime));
  }
  result.total_seconds = secondsSince(start);
  return result;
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
      {"models",
       {{"anytime", modelsToJson(resolvedModels(options.anytime_models, traffic::VerificationAlgorithm::Anytime))},
        {"traditional",
         modelsToJson(resolvedModels(options.traditional_models, traffic::VerificationAlgorithm::Traditional))}}},
      {"ego",
       {{"length", options.ego.length}, {"width", options.ego.width}, {"tracking_margin", options.ego.tracking_margin}}}};
  if (result.trajectory) {
    json t = {{"source", options.trajectory_path.empty() ? "planner" : options.trajectory_path},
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
  if (result.traditional) j["traditional"] = verificationToJson(*result.traditional);
  if (result.anytime) j["anytime"] = verificationToJson(*result.anytime);
  if (result.traditional && result.anytime) j["comparison"] = comparisonToJson(*result.traditional, *result.anytime);
  j["timing"] = {{"read_s", result.read_seconds}, {"plan_s", result.plan_seconds}, {"total_s", result.total_seconds}};
  return j;
}

std::string trafficResultToSvg(const TrafficJobResult& result, int k) {
  const traffic::ScenarioVerification* v = result.anytime ? &*result.anytime : (result.traditional ? &*result.traditional : nullptr);
  require(v != nullptr && k >= 0 && k < static_cast<int>(v->steps.size()),
          "--plot-step: " + std::to_string(k) + " is not a verified step");
  const traffic::StepVerification& step = v->steps[static_cast<std::size_t>(k)];
  const std::string algorithm = result.anytime ? "Alg. 6.2" : "Alg. 6.1";

  SvgFigure figure(1, 1, 900.0, 640.0, 220.0);
  SvgPanel& panel = figure.panel(0, 0);
  panel.setAxisLabels("x / m", "y / m");
  panel.setTitle(result.scenario.benchmark_id + ", k = " + std::to_string(step.k) + " (t = " +
                 std::to_string(step.t).substr(0, std::to_string(step.t).find('.') + 3) + " s), " + algorithm + ": " +
                 (step.safe ? "safe" : "unsafe (interval " + std::to_string(step.first_colliding_interval) +
                                           ", participant " + std::to_string(step.colliding_participant) + ")"));

  // View: everything that moves, padded by 15 m (the road network may be far larger).
  WorldBox view;
  for (const traffic::Polygon& p : step.ego) includeBox(view, p.vertices);
  for (const traffic::Obstacle& o : result.scenario.obstacles) {
    if (const auto state = o.stateAt(step.time_step)) {
      for (const traffic::Polygon& p : traffic::obstacleBody(o, *state)) includeBox(view, p.vertices);
    }
  }
  if (!view.empty()) {
    constexpr double kPad = 15.0;
    panel.setLimits({view.x_min - kPad, view.x_max + kPad, view.y_min - kPad, view.y_max + kPad});
  }

  const Style lanelet_style = Style::filledOutlined(Color{235, 235, 235}, 1.0, Color{150, 150, 150}, 0.6);
  for (const traffic::Lanelet& l : result.scenario.lanelets) {
    panel.polygon(toPoints(traffic::laneletPolygon(l).vertices), lanelet_style);
  }
  figure.addLegendEntry("lanelets", lanelet_style);

  static const Color kParticipantColors[] = {{31, 119, 180}, {44, 160, 44}, {148, 103, 189}, {140, 86, 75},
                                             {23, 190, 207}, {188, 189, 34}};
  const Color white{255, 255, 255};
  for (std::size_t i = 0; i < step.participants.size(); ++i) {
    const traffic::ParticipantVerdict& p = step.participants[i];
    const Color base = kParticipantColors[i % std::size(kParticipantColors)];
    const std::size_t n = p.occupancy.size();
    for (std::size_t j = n; j-- > 0;) {  // later intervals first, lighter
      const traffic::OccupancySet& o = p.occupancy[j];
      if (o.whole_plane) continue;
      const double lightness = n > 1 ? 0.8 * static_cast<double>(j) / static_cast<double>(n - 1) : 0.0;
      const Style style = Style::filledOutlined(Color::mix(base, white, lightness), 0.9, base, 0.4);
      for (const traffic::Polygon& part : o.parts) {
        if (part.vertices.size() >= 3) panel.polygon(toPoints(part.vertices), style);
      }
    }
    figure.addLegendEntry("occupancy of " + std::to_string(p.participant_id) + (p.collision ? " (collision)" : ""),
                          Style::filled(Color::mix(base, white, 0.4), 0.9));
  }
  const Color ego_color{214, 39, 40};
  const std::size_t n = step.ego.size();
  for (std::size_t j = n; j-- > 0;) {
    const double lightness = n > 1 ? 0.8 * static_cast<double>(j) / static_cast<double>(n - 1) : 0.0;
    panel.polygon(toPoints(step.ego[j].vertices),
                  Style::filledOutlined(Color::mix(ego_color, white, lightness), 0.8, ego_color, 0.4));
  }
  figure.addLegendEntry("ego occupancy T_k^(j)", Style::filled(Color::mix(ego_color, white, 0.4), 0.8));

  const Style body_style = Style::filledOutlined(Color{20, 40, 110}, 1.0, Color{0, 0, 0}, 0.8);
  for (const traffic::Obstacle& o : result.scenario.obstacles) {
    const auto state = o.stateAt(step.time_step);
    if (!state) continue;
    for (const traffic::Polygon& p : traffic::obstacleBody(o, *state)) panel.polygon(toPoints(p.vertices), body_style);
    panel.text({state->position.x(), state->position.y() + 3.0}, std::to_string(o.id), 12.0, "middle");
  }
  figure.addLegendEntry("obstacles at t_k", body_style);
  if (result.trajectory) {
    const traffic::TrajectorySample s = result.trajectory->at(std::clamp(step.t, result.trajectory->startTime(), result.trajectory->endTime()));
    const Style ego_body = Style::filledOutlined(Color{255, 255, 255}, 1.0, Color{0, 0, 0}, 1.0);
    panel.polygon(toPoints(traffic::orientedRectangle(s.position, result.ego.length, result.ego.width, s.theta).vertices), ego_body);
    figure.addLegendEntry("ego at t_k", ego_body);
  }
  return figure.render();
}

}  // namespace safeset
