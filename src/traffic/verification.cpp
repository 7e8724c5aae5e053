#include "safeset/traffic/verification.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <numbers>
#include <thread>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/traffic/broad_phase.hpp"

namespace safeset::traffic {

namespace {

double secondsBetween(VerificationClock::time_point a, VerificationClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void requireSizes(const std::vector<Polygon>& ego, const std::vector<OccupancyModelKind>& models, const char* algorithm) {
  require(!models.empty(), std::string(algorithm) + ": at least one occupancy model is needed");
  require(!ego.empty(), std::string(algorithm) + ": the ego occupancy vector T_k is empty");
}

void finishVerdict(ParticipantVerdict& verdict, const std::vector<bool>& collision) {
  verdict.collision = false;
  verdict.first_colliding_interval = 0;
  for (std::size_t j = 0; j < collision.size(); ++j) {
    if (collision[j]) {
      verdict.collision = true;
      verdict.first_colliding_interval = static_cast<int>(j) + 1;
      break;
    }
  }
}

Point rotate(const Point& p, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

}  // namespace

OccupancyVector lazyUpdate(OccupancyVector previous) {
  if (!previous.empty()) std::rotate(previous.begin(), previous.begin() + 1, previous.end());
  return previous;
}

std::vector<OccupancyModelKind> defaultModels(VerificationAlgorithm algorithm) {
  if (algorithm == VerificationAlgorithm::Traditional) {
    return {OccupancyModelKind::AccelerationBased, OccupancyModelKind::LaneFollowing};
  }
  return {OccupancyModelKind::InfiniteAcceleration, OccupancyModelKind::AccelerationBased,
          OccupancyModelKind::LaneFollowing};
}

ParticipantVerdict traditionalVerification(ParticipantPredictor& predictor, const ObstacleState& observed,
                                           const std::vector<Polygon>& ego,
                                           const std::vector<OccupancyModelKind>& models) {
  requireSizes(ego, models, "Alg. 6.1");
  const Stopwatch start;
  ParticipantVerdict verdict;
  verdict.participant_id = predictor.participantId();
  verdict.parameters_changed = predictor.updateModelParameters(observed);  // line 1
  const std::size_t n = ego.size();
  std::vector<bool> collision(n, false);
  verdict.occupancy.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const int interval = static_cast<int>(j) + 1;
    OccupancySet o = predictor.occupancy(models.front(), interval);  // line 3
    for (std::size_t i = 1; i < models.size(); ++i) o = intersect(o, predictor.occupancy(models[i], interval));
    collision[j] = intersects(o, ego[j]);  // line 4
    ++verdict.collision_checks;
    verdict.occupancy[j] = std::move(o);
  }
  finishVerdict(verdict, collision);  // line 6
  verdict.models_used.assign(n, static_cast<int>(models.size()));
  verdict.models_refined = verdict.models_used;
  verdict.total_seconds = verdict.verdict_seconds = start.seconds();
  return verdict;
}

ParticipantVerdict anytimeVerification(ParticipantPredictor& predictor, const ObstacleState& observed,
                                       const std::vector<Polygon>& ego,
                                       const std::vector<OccupancyModelKind>& models, AnytimeMemory& memory,
                                       const AnytimeOptions& options) {
  requireSizes(ego, models, "Alg. 6.2");
  const Stopwatch start;
  auto expired = [&options] { return options.deadline && VerificationClock::now() >= *options.deadline; };
  const std::size_t n = ego.size();
  const int n_models = static_cast<int>(models.size());
  ParticipantVerdict verdict;
  verdict.participant_id = predictor.participantId();

  // Lines 1-8. The parameters must be updated even if the deadline has passed: the memory
  // passed to the next step has to match the predictor's parameters.
  verdict.parameters_changed = predictor.updateModelParameters(observed);
  const bool reuse = !verdict.parameters_changed && memory.occupancy.size() == n;
  std::vector<bool> reused_free(n, false);  // c^(j) known false without a check
  std::vector<bool> has_reused(n, false);   // O_k^(j) contains a reused set
  std::vector<bool> collided_before(n, false);  // c^(j) was true with all models at k - 1
  if (reuse) {
    verdict.occupancy = lazyUpdate(std::move(memory.occupancy));
    for (std::size_t j = 0; j + 1 < n; ++j) has_reused[j] = !verdict.occupancy[j].whole_plane;
    if (options.ego_unchanged && memory.collision_free.size() == n) {
      for (std::size_t j = 0; j + 1 < n; ++j) reused_free[j] = memory.collision_free[j + 1];
    }
    if (options.ego_unchanged && memory.collided.size() == n) {
      for (std::size_t j = 0; j + 1 < n; ++j) collided_before[j] = memory.collided[j + 1];
    }
  } else {
    verdict.occupancy.assign(n, OccupancySet::plane());
  }
  verdict.occupancy[n - 1] = OccupancySet::plane();
  reused_free[n - 1] = false;
  has_reused[n - 1] = false;
  // fresh[j]: the intersection of this step's models alone; O_k^(j) = reused ∩ fresh[j]. The
  // check tests fresh[j] first (no intersection needed when it is already collision-free) and
  // forms reused ∩ fresh[j] only when fresh[j] meets T. Once all models are in, fresh[j] is
  // stored for the next step (it is Alg. 6.1's set; keeping the reused part too would pile up
  // intersections, i.e. vertices, over N steps).
  std::vector<OccupancySet> fresh(n, OccupancySet::plane());
  std::vector<std::optional<OccupancySet>> combined(n);  // reused ∩ fresh, if formed for the last check
  auto addModel = [&](std::size_t j, int model_index) {
    OccupancySet q = predictor.occupancy(models[static_cast<std::size_t>(model_index)], static_cast<int>(j) + 1);
    fresh[j] = model_index == 0 ? std::move(q) : intersect(fresh[j], q);
    combined[j].reset();
  };
  auto collides = [&](std::size_t j) {
    ++verdict.collision_checks;
    if (fresh[j].whole_plane) {  // line 11: the reused set alone (the plane collides)
      return !has_reused[j] || (!verdict.occupancy[j].empty() && intersects(verdict.occupancy[j], ego[j]));
    }
    if (fresh[j].empty() || !intersects(fresh[j], ego[j])) return false;
    if (!has_reused[j]) return true;
    ++verdict.collision_checks;
    combined[j] = intersect(verdict.occupancy[j], fresh[j]);
    return !combined[j]->empty() && intersects(*combined[j], ego[j]);
  };

  // Lines 9-17: fast verification, cheapest models first, a check after every refinement.
  std::vector<bool> collision(n, true);
  verdict.models_used.assign(n, 0);
  for (std::size_t j = 0; j < n && !verdict.deadline_reached; ++j) {
    int& m = verdict.models_used[j];
    if (reused_free[j]) {
      collision[j] = false;
      continue;
    }
    if (expired()) {
      verdict.deadline_reached = true;
      break;
    }
    if (collided_before[j]) {
      // Collided with all models at k - 1 (same plan, same absolute interval): it most likely
      // collides again, so the checks after the cheaper models would only cost time.
      while (m < n_models && !expired()) addModel(j, m++);
      if (m < n_models) {
        verdict.deadline_reached = true;
        break;
      }
    }
    collision[j] = collides(j);  // line 11
    while (collision[j] && m < n_models) {  // line 12
      if (expired()) {
        verdict.deadline_reached = true;
        break;
      }
      addModel(j, m++);            // line 14
      collision[j] = collides(j);  // line 15
    }
    // A collision with all models decides a_c and the first colliding interval: stop (the
    // remaining intervals stay unverified, i.e. colliding for the next step's reuse).
    if (collision[j] && m == n_models) break;
  }
  // Intervals after an early stop that were verified at k - 1 stay verified.
  for (std::size_t j = 0; j < n; ++j) collision[j] = collision[j] && !reused_free[j];
  finishVerdict(verdict, collision);  // line 18 (unverified intervals stay colliding)
  verdict.verdict_seconds = start.seconds();

  // Lines 19-23: refine with the remaining models while time is left.
  verdict.models_refined = verdict.models_used;
  if (options.refine) {
    for (std::size_t j = 0; j < n && !verdict.deadline_reached; ++j) {
      for (int& i = verdict.models_refined[j]; i < n_models; ++i) {
        if (expired()) {
          verdict.deadline_reached = true;
          break;
        }
        addModel(j, i);
      }
    }
  }
  // O_k as stored: all models (or nothing reused) -> fresh; some models -> reused ∩ fresh if
  // formed, else fresh; none -> the reused set. Each over-approximates the occupancy (6.3).
  for (std::size_t j = 0; j < n; ++j) {
    const int refined = verdict.models_refined[j];
    if (!has_reused[j] || refined == n_models) {
      verdict.occupancy[j] = std::move(fresh[j]);
    } else if (refined > 0) {
      verdict.occupancy[j] = combined[j] ? std::move(*combined[j]) : std::move(fresh[j]);
    }
  }
  // A verified interval stays verified for the next step (same absolute interval, same plan):
  // its exact occupancy from the next state is part of the one proven collision-free here.
  memory.occupancy = verdict.occupancy;
  memory.collision_free.assign(n, false);
  memory.collided.assign(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    memory.collision_free[j] = !collision[j];
    memory.collided[j] = collision[j] && verdict.models_used[j] == n_models;
  }
  verdict.total_seconds = start.seconds();
  return verdict;
}

std::vector<Polygon> obstacleBody(const Obstacle& obstacle, const ObstacleState& state) {
  std::vector<Polygon> body;
  auto place = [&](const Point& local) { return Point(state.position + rotate(local, state.orientation)); };
  for (const Rectangle& r : obstacle.shape.rectangles) {
    Polygon p{{}, true};
    for (const auto& [sl, sw] : {std::pair{1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}, {-1.0, -1.0}}) {
      p.vertices.push_back(place(r.center + rotate(Point(sl * 0.5 * r.length, sw * 0.5 * r.width), r.orientation)));
    }
    body.push_back(std::move(p));
  }
  for (const Circle& c : obstacle.shape.circles) {
    // Circumscribed regular octagon: apothem = radius.
    const double R = c.radius / std::cos(std::numbers::pi / 8.0);
    Polygon p{{}, true};
    for (int i = 0; i < 8; ++i) {
      const double a = (2 * i + 1) * std::numbers::pi / 8.0;
      p.vertices.push_back(place(c.center + R * Point(std::cos(a), std::sin(a))));
    }
    body.push_back(std::move(p));
  }
  for (const Polygon& poly : obstacle.shape.polygons) {
    Polygon p{{}, poly.convex};
    for (const Point& v : poly.vertices) p.vertices.push_back(place(v));
    body.push_back(std::move(p));
  }
  return body;
}

ScenarioVerification verifyScenario(const Scenario& scenario, const EgoTrajectory& trajectory,
                                    const ScenarioVerificationOptions& options) {
  require(options.steps >= 1, "verification: steps must be >= 1");
  require(options.horizon >= 1, "verification: horizon must be >= 1");
  require(!options.budget || options.budget->count() >= 0, "verification: the time budget must be >= 0");
  requireValidMeasurementError(options.measurement_error, "verification");
  for (const auto& [id, error] : options.participant_measurement_errors)
    requireValidMeasurementError(error, "verification: participant " + std::to_string(id));
  const std::vector<OccupancyModelKind> models =
      options.models.empty() ? defaultModels(options.algorithm) : options.models;
  const double dt = scenario.dt;
  const double t_first = options.first_time_step * dt;
  const double t_last = (options.first_time_step + options.steps - 1 + options.horizon) * dt;
  const double eps = 1e-9 * std::max(1.0, std::abs(t_last));
  require(trajectory.startTime() <= t_first + eps && trajectory.endTime() >= t_last - eps,
          "verification: the trajectory covers [" + std::to_string(trajectory.startTime()) + ", " +
              std::to_string(trajectory.endTime()) + "] s, but steps " + std::to_string(options.steps) +
              " with horizon " + std::to_string(options.horizon) + " need [" + std::to_string(t_first) + ", " +
              std::to_string(t_last) + "] s");

  ScenarioVerification result;
  struct Participant {
    const Obstacle* obstacle;
    std::unique_ptr<ParticipantPredictor> predictor;
    AnytimeMemory memory;
    bool present_before = false;
    bool memory_all_verified = false;  ///< memory = a discard's (planes, all verified)
  };
  std::vector<Participant> participants;
  std::vector<std::pair<int, std::vector<Polygon>>> statics;
  std::vector<const Obstacle*> sorted;
  for (const Obstacle& o : scenario.obstacles) sorted.push_back(&o);
  std::sort(sorted.begin(), sorted.end(), [](const Obstacle* a, const Obstacle* b) { return a->id < b->id; });
  for (const Obstacle* o : sorted) {
    if (o->role == ObstacleRole::Static) {
      result.static_obstacle_ids.push_back(o->id);
      statics.emplace_back(o->id, obstacleBody(*o, o->initial));
    } else {
      result.participant_ids.push_back(o->id);
      participants.push_back({o, nullptr, {}, false, false});
    }
  }

  for (int k = 0; k < options.steps; ++k) {
    StepVerification step;
    step.k = k;
    step.time_step = options.first_time_step + k;
    step.t = step.time_step * dt;
    const auto ego_start = VerificationClock::now();
    step.ego = egoOccupancies(trajectory, step.t, options.horizon, dt, options.ego);
    const auto start = VerificationClock::now();
    step.ego_seconds = secondsBetween(ego_start, start);
    AnytimeOptions anytime;
    anytime.refine = options.refine;
    anytime.ego_unchanged = k > 0;  // one fixed plan: T_k^(j) = T_{k-1}^(j+1)
    if (options.budget) anytime.deadline = start + *options.budget;

    std::vector<std::size_t> present;
    std::vector<ObstacleState> observed(participants.size());
    for (std::size_t p = 0; p < participants.size(); ++p) {
      const std::optional<ObstacleState> state = participants[p].obstacle->stateAt(step.time_step);
      if (!state) {
        participants[p].present_before = false;
        continue;
      }
      observed[p] = *state;
      if (!participants[p].present_before || !participants[p].predictor) {
        // First observation (or back after an absence): a fresh predictor, no reuse.
        const auto error = options.participant_measurement_errors.find(participants[p].obstacle->id);
        participants[p].predictor = std::make_unique<ParticipantPredictor>(
            scenario, *participants[p].obstacle, options.constraints, dt, options.horizon,
            error != options.participant_measurement_errors.end() ? error->second : options.measurement_error);
        participants[p].memory = {};
        participants[p].memory_all_verified = false;
      }
      participants[p].present_before = true;
      present.push_back(p);
    }
    std::vector<ParticipantVerdict> verdicts(present.size());
    // Broad phase: participants that cannot reach T_k are observed and need no model.
    std::vector<bool> discarded(present.size(), false);
    if (options.broad_phase) {
      const auto broad_start = VerificationClock::now();
      const EgoCorridor corridor = egoCorridor(step.ego);
      for (std::size_t i = 0; i < present.size(); ++i) {
        // Past Alg. 6.2's deadline nothing more is verified: the rest count as colliding.
        if (anytime.deadline && options.algorithm == VerificationAlgorithm::Anytime &&
            VerificationClock::now() >= *anytime.deadline)
          break;
        Participant& p = participants[present[i]];
        const ObstacleState& state = observed[present[i]];
        if (mayInteract(state, p.predictor->kinematicConstraintsAfter(state), p.predictor->bodyRadius(), dt, models,
                        corridor, p.predictor->measurementError()))
          continue;
        discarded[i] = true;
        ParticipantVerdict& v = verdicts[i];
        v.participant_id = p.obstacle->id;
        v.discarded = true;
        v.parameters_changed = p.predictor->observeDeferred(state);
        v.models_used.assign(step.ego.size(), 0);
        v.models_refined = v.models_used;
        // Alg. 6.2's memory: every interval verified, as the full computation would leave it;
        // the plane is a valid (trivial) over-approximation for the reused sets, which are
        // never checked again (a verified interval stays verified for the fixed plan). Its
        // circular shift is itself, so a repeated discard leaves it as it is.
        if (!p.memory_all_verified) {
          p.memory.occupancy.assign(step.ego.size(), OccupancySet::plane());
          p.memory.collision_free.assign(step.ego.size(), true);
          p.memory.collided.assign(step.ego.size(), false);
          p.memory_all_verified = true;
        }
        ++step.discarded_participants;
      }
      step.broad_phase_seconds = secondsBetween(broad_start, VerificationClock::now());
    }
    auto run = [&](std::size_t i) {
      if (discarded[i]) return;
      Participant& p = participants[present[i]];
      p.memory_all_verified = false;
      verdicts[i] = options.algorithm == VerificationAlgorithm::Traditional
                        ? traditionalVerification(*p.predictor, observed[present[i]], step.ego, models)
                        : anytimeVerification(*p.predictor, observed[present[i]], step.ego, models, p.memory, anytime);
    };
    if (options.parallel && present.size() > 1) {
      std::vector<std::exception_ptr> errors(present.size());
      std::vector<std::thread> threads;
      threads.reserve(present.size());
      for (std::size_t i = 0; i < present.size(); ++i) {
        if (discarded[i]) continue;
        threads.emplace_back([&, i] {
          try {
            run(i);
          } catch (...) {
            errors[i] = std::current_exception();
          }
        });
      }
      for (std::thread& t : threads) t.join();
      for (const std::exception_ptr& e : errors) {
        if (e) std::rethrow_exception(e);
      }
    } else {
      for (std::size_t i = 0; i < present.size(); ++i) run(i);
    }
    // Static obstacles: fixed polygons against every interval.
    const auto static_start = VerificationClock::now();
    for (const auto& [id, body] : statics) {
      const OccupancySet fixed{false, body};
      for (std::size_t j = 0; j < step.ego.size(); ++j) {
        if (intersects(fixed, step.ego[j])) {
          step.static_collisions.push_back(id);
          if (step.first_colliding_interval == 0 || static_cast<int>(j) + 1 < step.first_colliding_interval) {
            step.first_colliding_interval = static_cast<int>(j) + 1;
            step.colliding_participant = id;
          }
          break;
        }
      }
    }
    const auto end = VerificationClock::now();
    step.total_seconds = secondsBetween(start, end);
    // Verdict time: sequential runs add up, parallel ones take the slowest participant
    // (thread start-up is then only in total_seconds).
    double verdict_sum = 0.0, verdict_max = 0.0;
    for (const ParticipantVerdict& v : verdicts) {
      verdict_sum += v.verdict_seconds;
      verdict_max = std::max(verdict_max, v.verdict_seconds);
    }
    step.verdict_seconds = (options.parallel && verdicts.size() > 1 ? verdict_max : verdict_sum) +
                           step.broad_phase_seconds + secondsBetween(static_start, end);
    for (const ParticipantVerdict& v : verdicts) {
      if (v.collision && (step.first_colliding_interval == 0 || v.first_colliding_interval < step.first_colliding_interval)) {
        step.first_colliding_interval = v.first_colliding_interval;
        step.colliding_participant = v.participant_id;
      }
    }
    step.safe = step.first_colliding_interval == 0;
    step.participants = std::move(verdicts);
    result.steps.push_back(std::move(step));
  }
  return result;
}

}  // namespace safeset::traffic
