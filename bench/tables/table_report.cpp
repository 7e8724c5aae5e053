// Regenerates Tables 3.2–3.7 and the Fig. 3.11 volume comparison of the dissertation as a
// report (markdown + CSV) with the dissertation's numbers side by side, our times (modelling and
// solve separately) and the ratio, and a scaling table beyond the dissertation (MSD N = 10..50).
//
//   table_report [--out DIR] [--tables 3.2,3.5,...|all] [--max-n N] [--examples DIR]
//
// Problems are read from the example specs (examples/msd_chain/*.yaml,
// examples/double_integrator_dt/*.yaml) so the report and the CLI solve the same problems.
// Every configuration is run once, in this process, one after another (medians over repeated
// runs are in bench/bench_synthesis.cpp). Values that differ from the dissertation by more than
// 10 % are marked "≠" in the flag column; docs/tables.md explains each of them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/core/stopwatch.hpp"
#include "safeset/jobs/reach_job.hpp"
#include "safeset/formats/spec.hpp"
#include "safeset/formats/spec_problem.hpp"
#include "safeset/jobs/synth_job.hpp"
#include "safeset/reach/reachable_set.hpp"
#include "safeset/sets/reduce.hpp"
#include "safeset/sets/vertices.hpp"
#include "safeset/synthesis/small_disturbance_feedback.hpp"
#include "safeset/synthesis/generator_rules.hpp"
#include "safeset/synthesis/invariant_baselines.hpp"
#include "safeset/synthesis/large_safe_set.hpp"
#include "safeset/synthesis/scaled_state_feedback.hpp"
#include "safeset/synthesis/small_rci.hpp"
#include "safeset/synthesis/small_state_feedback.hpp"

namespace fs = std::filesystem;
using namespace safeset;

namespace {

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string numg(double v) {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

/// Tables 3.6/3.7 head their column log(det(S*)), but the tabulated numbers are det(B*)^{1/n_x}
/// (B* = S*^{1/2}, the geometric mean of its eigenvalues, YALMIP's geomean of the root): they are
/// positive although c + B e_i ∈ Z ⊆ X = [-1,1]^{n_x} with c the centre bounds det B <= Π B_ii <= 1
/// (Hadamard), and exp(log det S / (2 n_x)) of ours reproduces N = 2 to 0.5 % (0.322/0.699/0.844
/// against 0.321/0.695/0.840 in Table 3.6 (a), 0.817 against 0.817 in Table 3.7).
double dissertationLogDetValue(double log_det_s, int n_x) { return std::exp(log_det_s / (2.0 * n_x)); }

/// "log det S (det(B)^{1/n})".
std::string logDetCell(double log_det_s, int n_x) {
  return num(log_det_s) + " (" + num(dissertationLogDetValue(log_det_s, n_x)) + ")";
}

// "≠" if ours and theirs differ by more than 10 % (relative to theirs).
bool differs(double ours, double theirs) {
  if (!std::isfinite(ours) || !std::isfinite(theirs)) return true;
  return std::abs(ours - theirs) > 0.1 * std::max(std::abs(theirs), 1e-12);
}

struct Table {
  std::string id, title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> notes;
};

struct Run {
  bool ok = false;
  std::string error;
  SafeSetResult result;
  double peak_mib = NAN;  ///< peak resident memory of the process during the run (Linux), MiB
};

/// Linux keeps the peak resident set (VmHWM) per process; writing "5" to /proc/self/clear_refs
/// resets it, so the peak of one run is VmHWM read after it. NaN where /proc is not available.
void resetPeakMemory() {
  std::ofstream clear("/proc/self/clear_refs");
  if (clear) clear << "5";
}

double peakMemoryMib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return NAN;
}

Run attempt(const std::function<SafeSetResult()>& f) {
  Run r;
  resetPeakMemory();
  try {
    r.result = f();
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = e.what();
    if (r.error.size() > 90) r.error = r.error.substr(0, 87) + "...";
  }
  r.peak_mib = peakMemoryMib();
  return r;
}

std::string timeCell(const Run& r) {
  if (!r.ok) return "error";
  return num(r.result.timing.total_seconds) + " (" + num(r.result.timing.model_seconds) + " / " +
         num(r.result.timing.solve_seconds) + " / " + num(r.result.timing.certify_seconds) + ")";
}

std::string ratioCell(const Run& r, double theirs) {
  if (!r.ok || !(theirs > 0.0)) return "–";
  return numg(r.result.timing.total_seconds / theirs);
}

double value(const Run& r, const std::string& key) {
  if (!r.ok) return NAN;
  const auto it = r.result.values.find(key);
  return it == r.result.values.end() ? NAN : it->second;
}

void progress(const std::string& line) { std::cerr << "table_report: " << line << std::endl; }

void logRow(const std::vector<std::string>& row) {
  std::string line = "row:";
  for (const std::string& cell : row) line += " | " + cell;
  progress(line);
}

// ---- dissertation numbers ------------------------------------------------------------------

struct T32 { int N; double eps, time; int order, k; };
const std::vector<T32> kTable32 = {
    {2, 1e-1, 0.079, 1, 42},  {2, 1e-2, 0.029, 1, 60},  {2, 1e-3, 0.041, 1, 96},
    {3, 1e-1, 0.026, 1, 42},  {3, 1e-2, 0.045, 1, 60},  {3, 1e-3, 0.120, 1, 96},
    {4, 1e-1, 0.039, 3, 42},  {4, 1e-2, 0.070, 2, 60},  {4, 1e-3, 0.173, 2, 96},
    {5, 1e-1, 0.061, 10, 42}, {5, 1e-2, 0.135, 5, 66},  {5, 1e-3, 0.280, 3, 97},
    {6, 1e-1, 0.122, 18, 43}, {6, 1e-2, 0.251, 13, 71}, {6, 1e-3, 0.567, 12, 102},
    {7, 1e-1, 0.207, 21, 43}, {7, 1e-2, 0.407, 17, 74}, {7, 1e-3, 0.747, 16, 104}};
struct T35 { int N; double eps, time, min_i; };
const std::vector<T35> kTable35 = {
    {2, 1e-1, 0.017, 1.475}, {2, 1e-2, 0.052, 1.826}, {2, 1e-3, 0.155, 1.859},
    {3, 1e-1, 0.016, 1.165}, {3, 1e-2, 0.094, 1.420}, {3, 1e-3, 0.380, 1.451},
    {4, 1e-1, 0.001, 1.000}, {4, 1e-2, 0.115, 1.134}, {4, 1e-3, 0.549, 1.161},
    {5, 1e-1, 0.001, 1.000}, {5, 1e-2, 0.086, 1.018}, {5, 1e-3, 0.239, 1.005},
    {6, 1e-1, 0.002, 1.000}, {6, 1e-2, 0.003, 1.000}, {6, 1e-3, 1.119, 1.025},
    {7, 1e-1, 0.004, 1.000}, {7, 1e-2, 0.313, 1.013}, {7, 1e-3, 1.219, 1.015}};
struct T33 { int N, min_gen; double time, s_x; };
const std::vector<T33> kTable33 = {{2, 16, 0.184, 0.130}, {3, 38, 0.229, 0.142}, {4, 56, 0.419, 0.144},
                                   {5, 68, 0.634, 0.145}, {6, 84, 7.837, 0.145}, {7, 98, 2.974, 0.146}};
struct T34 { int N, order; double time, s_x; };
const std::vector<T34> kTable34 = {
    {2, 1, 0.109, 0.053}, {2, 2, 0.205, 0.045}, {2, 3, 0.118, 0.043}, {3, 1, 0.170, 0.057},
    {3, 2, 0.285, 0.053}, {3, 3, 0.365, 0.051}, {4, 1, 0.349, 0.066}, {4, 2, 0.738, 0.058},
    {4, 3, 1.028, 0.050}, {5, 1, 1.306, 0.083}, {5, 2, 1.775, 0.049}, {5, 3, 4.857, 0.046},
    {6, 1, 4.887, 0.094}, {6, 2, 7.684, 0.067}, {6, 3, 11.475, 0.067}, {7, 1, 3.109, 0.116},
    {7, 2, 6.345, 0.075}, {7, 3, 27.862, 0.066}};
struct T36 { int N, k; double time_a, logdet_a, time_b, logdet_b; };
const std::vector<T36> kTable36 = {
    {2, 5, 0.168, 0.321, 0.043, 0.363},   {2, 10, 0.109, 0.695, 0.092, 0.681},
    {2, 15, 0.232, 0.840, 0.193, 0.787},  {2, 20, 0.424, 0.840, 0.289, 0.787},
    {3, 5, 0.158, 0.381, 0.137, 0.461},   {3, 10, 0.579, 0.672, 0.442, 0.692},
    {3, 15, 0.980, 0.785, 0.933, 0.785},  {3, 20, 1.385, 0.785, 1.297, 0.788},
    {4, 5, 0.326, 0.243, 0.354, 0.311},   {4, 10, 0.995, 0.511, 1.074, 0.489},
    {4, 15, 2.522, 0.678, 2.450, 0.581},  {4, 20, 3.266, 0.678, 3.386, 0.598},
    {5, 5, 0.824, 0.383, 0.857, 0.495},   {5, 10, 2.299, 0.604, 2.529, 0.650},
    {5, 15, 5.915, 0.728, 6.260, 0.721},  {5, 20, 5.968, 0.734, 6.605, 0.736},
    {6, 5, 0.921, 0.349, 0.981, 0.439},   {6, 10, 3.289, 0.560, 3.279, 0.598},
    {6, 15, 7.378, 0.630, 7.690, 0.679},  {6, 20, 12.382, 0.639, 13.631, 0.704},
    {7, 5, 1.373, 0.295, 1.425, 0.372},   {7, 10, 5.096, 0.497, 4.858, 0.532},
    {7, 15, 14.448, 0.580, 14.089, 0.616}, {7, 20, 25.602, 0.609, 26.819, 0.647}};
struct T37 { int N, min_order; double time, logdet; };
const std::vector<T37> kTable37 = {{2, 1, 0.122, 0.817}, {3, 1, 0.140, 0.841}, {4, 1, 0.349, 0.730},
                                   {5, 1, 0.634, 0.790}, {6, 2, 0.981, 0.730}, {7, 2, 1.481, 0.688}};

// ---- report state --------------------------------------------------------------------------

struct Context {
  fs::path examples;
  int max_n = 7;
  double time_limit = kInf;  // seconds per solver call of the scaling table (--time-limit)
  std::vector<int> scaling_sizes{10, 20, 50};  // N of the scaling table (--scaling-sizes)
  std::set<std::string> tables;
  std::map<int, SafeSetProblem> msd;                 // by N
  std::map<std::pair<int, double>, Run> small_sets;  // alg3.1 by (N, eps)
  std::map<std::pair<int, double>, Run> scaled_sets; // alg3.3 by (N, eps)
  std::map<int, Run> rci100;                          // (3.15) with 100 generators by N
  bool wants(const std::string& id) const { return tables.count("all") || tables.count(id); }
};

const SafeSetProblem& msdProblem(Context& c, int N) {
  auto it = c.msd.find(N);
  if (it == c.msd.end()) {
    const fs::path path = c.examples / "msd_chain" / ("msd_" + std::to_string(N) + "_alg3.3.yaml");
    it = c.msd.emplace(N, makeSafeSetProblem(loadSpec(path.string()))).first;
  }
  return it->second;
}

const Run& smallSet(Context& c, int N, double eps) {
  auto it = c.small_sets.find({N, eps});
  if (it != c.small_sets.end()) return it->second;
  const SafeSetProblem& p = msdProblem(c, N);
  SmallStateFeedbackOptions o;
  o.epsilon = eps;
  progress("alg3.1 N=" + std::to_string(N) + " eps=" + numg(eps));
  return c.small_sets.emplace(std::make_pair(N, eps), attempt([&] { return smallStateFeedback(p, o); }))
      .first->second;
}

const Run& scaledSet(Context& c, int N, double eps) {
  auto it = c.scaled_sets.find({N, eps});
  if (it != c.scaled_sets.end()) return it->second;
  const Run& small = smallSet(c, N, eps);
  Run r;
  if (!small.ok) {
    r.error = "no alg3.1 set: " + small.error;
  } else {
    ScaledStateFeedbackOptions o;
    o.epsilon = eps;
    progress("alg3.3 N=" + std::to_string(N) + " eps=" + numg(eps));
    r = attempt([&] { return scaledStateFeedback(msdProblem(c, N), small.result, o); });
  }
  return c.scaled_sets.emplace(std::make_pair(N, eps), r).first->second;
}

const Run& rci100(Context& c, int N) {
  auto it = c.rci100.find(N);
  if (it != c.rci100.end()) return it->second;
  SmallRciOptions o;
  o.generators = 100;
  o.scaling_point = Vector::Zero(2 * N);
  progress("cop3.15 N=" + std::to_string(N) + " gen=100");
  return c.rci100.emplace(N, attempt([&] { return smallRci(msdProblem(c, N), o); })).first->second;
}

// ---- the tables ----------------------------------------------------------------------------

Table table32(Context& c) {
  Table t{"3.2", "Small safe sets by Alg. 3.1 (MSD chain)",
          {"N", "ε", "time [s] total (model / solve / certify)", "diss. [s]", "ratio", "order", "diss.", "k_Kx", "diss.", "flag"},
          {}, {}};
  for (const T32& d : kTable32) {
    if (d.N > c.max_n) continue;
    const Run& r = smallSet(c, d.N, d.eps);
    const double order = value(r, "order"), k = r.ok ? r.result.return_step : NAN;
    const bool flag = differs(order, d.order) || differs(k, d.k);
    t.rows.push_back({std::to_string(d.N), numg(d.eps), r.ok ? timeCell(r) : "error: " + r.error, num(d.time),
                      ratioCell(r, d.time), num(order, 0), std::to_string(d.order), num(k, 0), std::to_string(d.k),
                      flag ? "≠" : ""});
  }
  return t;
}

Table table35(Context& c) {
  Table t{"3.5", "Large safe sets by Alg. 3.3 (MSD chain)",
          {"N", "ε", "time [s] total (model / solve / certify)", "diss. [s]", "ratio", "min(I)", "diss.", "flag"}, {}, {}};
  for (const T35& d : kTable35) {
    if (d.N > c.max_n) continue;
    const Run& r = scaledSet(c, d.N, d.eps);
    const double alpha = r.ok && r.result.scaling ? *r.result.scaling : NAN;
    t.rows.push_back({std::to_string(d.N), numg(d.eps), r.ok ? timeCell(r) : "error: " + r.error, num(d.time),
                      ratioCell(r, d.time), num(alpha), num(d.min_i), differs(alpha, d.min_i) ? "≠" : ""});
  }
  return t;
}

Table table33(Context& c) {
  Table t{"3.3", "Small RCI sets by (3.15), x̂ = centre(X) (MSD chain)",
          {"N", "min gen", "diss.", "time [s] gen=100 total (model / solve / certify)", "diss. [s]", "ratio", "s_X*", "diss.", "flag"},
          {}, {}};
  for (const T33& d : kTable33) {
    if (d.N > c.max_n) continue;
    SmallRciOptions o;
    o.scaling_point = Vector::Zero(2 * d.N);
    progress("cop3.15 N=" + std::to_string(d.N) + " generator search");
    const Run search = attempt([&] { return smallRci(msdProblem(c, d.N), o); });
    const Run& r = rci100(c, d.N);
    const double gen = value(search, "generators");
    const double s_x = r.ok ? r.result.cost : NAN;
    t.rows.push_back({std::to_string(d.N), search.ok ? num(gen, 0) : "error: " + search.error, std::to_string(d.min_gen),
                      r.ok ? timeCell(r) : "error: " + r.error, num(d.time), ratioCell(r, d.time), num(s_x),
                      num(d.s_x), differs(gen, d.min_gen) || differs(s_x, d.s_x) ? "≠" : ""});
  }
  return t;
}

Table table34(Context& c) {
  Table t{"3.4", "Small safe sets by Alg. 3.2, x̂ = centre(X), k_x0 = 3 (MSD chain)",
          {"N", "o_x0", "time [s] total (model / solve / certify)", "diss. [s]", "ratio", "s_X*", "diss.", "flag"}, {}, {}};
  for (const T34& d : kTable34) {
    if (d.N > c.max_n) continue;
    SmallDisturbanceFeedbackOptions o;
    o.order = d.order;
    o.steps = 3;
    o.scaling_point = Vector::Zero(2 * d.N);
    progress("alg3.2 N=" + std::to_string(d.N) + " order=" + std::to_string(d.order));
    const Run r = attempt([&] { return smallDisturbanceFeedback(msdProblem(c, d.N), o); });
    const double s_x = r.ok ? r.result.cost : NAN;
    t.rows.push_back({std::to_string(d.N), std::to_string(d.order), r.ok ? timeCell(r) : "error: " + r.error,
                      num(d.time), ratioCell(r, d.time), num(s_x), num(d.s_x), differs(s_x, d.s_x) ? "≠" : ""});
  }
  return t;
}

Table table36(Context& c) {
  Table t{"3.6", "Large safe parallelotopes by (3.20), log det cost (MSD chain)",
          {"N", "k_x0", "(a) G = reduce(S*_Kx, 1): time [s] total (model / solve / certify)", "diss. [s]", "ratio",
           "log det S* (det(B*)^(1/n))", "diss.", "(b) G = reduce(Z*_(3.15), 1): time [s]", "diss. [s]",
           "log det S* (det(B*)^(1/n))", "diss.", "flag"},
          {}, {}};
  for (const T36& d : kTable36) {
    if (d.N > c.max_n) continue;
    const SafeSetProblem& p = msdProblem(c, d.N);
    const Run& recurrent = smallSet(c, d.N, 1e-2);
    const Run& scaled = scaledSet(c, d.N, 1e-2);
    const Run& rci = rci100(c, d.N);
    auto solve = [&](const Run& source, const std::string& label) {
      if (!recurrent.ok || !source.ok) return Run{false, "missing input set", {}};
      LargeSafeSetOptions o;
      o.steps = d.k;
      o.cost = VolumeCost::LogDet;
      o.fixed_generators = reduce(source.result.safe_set, 1, ReductionMethod::Pca).generators();
      progress("cop3.20 N=" + std::to_string(d.N) + " k=" + std::to_string(d.k) + " " + label);
      return attempt([&] { return largeZeroTerminal(p, recurrent.result, o); });
    };
    const Run a = solve(scaled, "G from alg3.3");
    const Run b = solve(rci, "G from (3.15)");
    const double la = a.ok ? a.result.cost : NAN, lb = b.ok ? b.result.cost : NAN;
    const int n_x = 2 * d.N;
    t.rows.push_back({std::to_string(d.N), std::to_string(d.k), a.ok ? timeCell(a) : "error: " + a.error,
                      num(d.time_a), ratioCell(a, d.time_a), logDetCell(la, n_x), num(d.logdet_a),
                      b.ok ? timeCell(b) : "error: " + b.error, num(d.time_b), logDetCell(lb, n_x), num(d.logdet_b),
                      differs(dissertationLogDetValue(la, n_x), d.logdet_a) ||
                              differs(dissertationLogDetValue(lb, n_x), d.logdet_b)
                          ? "≠"
                          : ""});
  }
  return t;
}

Table table37(Context& c) {
  Table t{"3.7", "Large RCI sets by (3.23), k_x0 = 1, log det cost, G = reduce(Z*_(3.15), o) (MSD chain)",
          {"N", "min order", "diss.", "order 3: time [s] total (model / solve / certify)", "diss. [s]", "ratio",
           "log det S* (det(B*)^(1/n))", "diss.", "flag"},
          {}, {}};
  for (const T37& d : kTable37) {
    if (d.N > c.max_n) continue;
    const SafeSetProblem& p = msdProblem(c, d.N);
    const Run& rci = rci100(c, d.N);
    auto solve = [&](Index order) {
      if (!rci.ok) return Run{false, "no (3.15) set: " + rci.error, {}};
      LargeSafeSetOptions o;
      o.steps = 1;
      o.cost = VolumeCost::LogDet;
      o.fixed_generators = reduce(rci.result.safe_set, order, ReductionMethod::Pca).withoutZeroGenerators().generators();
      progress("cop3.23 N=" + std::to_string(d.N) + " order=" + std::to_string(order));
      return attempt([&] { return largeSelfReturning(p, o); });
    };
    int min_order = -1;
    for (Index o = 1; o <= 3 && min_order < 0; ++o) {
      if (solve(o).ok) min_order = static_cast<int>(o);
    }
    const Run r3 = solve(3);
    const double l3 = r3.ok ? r3.result.cost : NAN;
    t.rows.push_back({std::to_string(d.N), min_order > 0 ? std::to_string(min_order) : "> 3",
                      std::to_string(d.min_order), r3.ok ? timeCell(r3) : "error: " + r3.error, num(d.time),
                      ratioCell(r3, d.time), logDetCell(l3, 2 * d.N), num(d.logdet),
                      differs(min_order, d.min_order) || differs(dissertationLogDetValue(l3, 2 * d.N), d.logdet)
                          ? "≠"
                          : ""});
  }
  return t;
}

double zonotopeArea(const Zonotope& z) {
  // Area of a 2-D zonotope <c, G>: 4 Σ_{i<j} |det [g_i g_j]|.
  double a = 0.0;
  const Matrix& g = z.generators();
  for (Index i = 0; i < g.cols(); ++i) {
    for (Index j = i + 1; j < g.cols(); ++j) a += std::abs(g(0, i) * g(1, j) - g(1, i) * g(0, j));
  }
  return 4.0 * a;
}

Table figure311(Context& c) {
  Table t{"fig3.11", "RCI set volumes by (3.23), k_x0 = 1, relative to Alg. 2.2 (DT double integrator)",
          {"generators", "sum", "geomean", "logdet", "box"}, {}, {}};
  const fs::path spec_path = c.examples / "double_integrator_dt" / "cop3.23_sum.yaml";
  const SafeSetProblem p = makeSafeSetProblem(loadSpec(spec_path.string()));
  progress("alg2.2 (MRCI reference)");
  double reference = NAN;
  try {
    RciInnerOptions o;
    o.epsilon = 1e-10;
    reference = rciInner(p, o).volume;
    t.notes.push_back("Alg. 2.2 (ε = 1e-10) area " + num(reference, 4) + ".");
  } catch (const std::exception& e) {
    t.notes.push_back(std::string("Alg. 2.2 failed: ") + e.what());
  }
  for (const Index count : {2, 4, 8, 16, 32}) {
    std::vector<std::string> row{std::to_string(count)};
    for (const VolumeCost cost : {VolumeCost::Sum, VolumeCost::GeometricMean, VolumeCost::LogDet, VolumeCost::Box}) {
      LargeSafeSetOptions o;
      o.steps = 1;
      o.cost = cost;
      o.fixed_generators = count == 2 ? Matrix(Matrix::Identity(2, 2)) : halfCircleGenerators(count);
      progress("cop3.23 DT generators=" + std::to_string(count) + " cost=" + toString(cost));
      const Run r = attempt([&] { return largeSelfReturning(p, o); });
      row.push_back(r.ok ? num(zonotopeArea(r.result.safe_set) / reference, 3) : "0 (infeasible)");
    }
    t.rows.push_back(row);
  }
  t.notes.push_back("generators = 2 is G_fixed = I, the others points on the upper half circle; the "
                    "dissertation reports volume 0 (infeasible) for G_fixed = I and ratios approaching 1 "
                    "as generators are added (Fig. 3.11; its values are only plotted).");
  return t;
}

Table scaling(Context& c) {
  Table t{"scaling", "Beyond the dissertation: MSD chain N = 10, 20, 50",
          {"N", "n_x", "method", "time [s] total (model / solve / certify)", "program (vars / rows / nonzeros)",
           "peak memory [MiB]", "result"},
          {},
          {}};
  for (const int N : c.scaling_sizes) {
    const SafeSetProblem& p = msdProblem(c, N);
    const Run& small = smallSet(c, N, 1e-2);
    t.rows.push_back({std::to_string(N), std::to_string(2 * N), "alg3.1 ε=1e-2",
                      small.ok ? timeCell(small) : "error: " + small.error, "no program", num(small.peak_mib, 0),
                      small.ok ? "order " + num(value(small, "order"), 0) + ", k_Kx " +
                                     std::to_string(small.result.return_step)
                               : ""});
    logRow(t.rows.back());  // the log keeps the row if a later run is killed
    const Run& scaled = scaledSet(c, N, 1e-2);
    t.rows.push_back({std::to_string(N), std::to_string(2 * N), "alg3.3 ε=1e-2",
                      scaled.ok ? timeCell(scaled) : "error: " + scaled.error, "no program", num(scaled.peak_mib, 0),
                      scaled.ok && scaled.result.scaling ? "min(I) " + num(*scaled.result.scaling) : ""});
    logRow(t.rows.back());  // the log keeps the row if a later run is killed
    if (scaled.ok) {
      // What Alg. 3.1/3.3 are measured against: the closed-loop reachable sets of the final set
      // themselves (reachClosedLoop over k_Kx steps, time points and intervals, no containment
      // test, no reduction), the fastest median of three.
      std::vector<double> seconds;
      for (int r = 0; r < 3; ++r) {
        const Stopwatch watch;
        const ReachSequence seq =
            reachClosedLoop(p.model, small.result.controller.K, scaled.result.safe_set, small.result.return_step);
        seconds.push_back(watch.seconds());
        if (seq.time_point.empty()) seconds.back() = NAN;
      }
      std::sort(seconds.begin(), seconds.end());
      const double products = seconds[1];
      t.rows.push_back({std::to_string(N), std::to_string(2 * N), "reach products (k_Kx steps)", num(products), "no program",
                        "", "alg3.1 / products " + num(small.result.timing.total_seconds / products) +
                                ", alg3.3 / products " + num(scaled.result.timing.total_seconds / products)});
      logRow(t.rows.back());
    }
    for (const VolumeCost cost : {VolumeCost::Sum, VolumeCost::LogDet}) {
      Run r;
      if (scaled.ok && small.ok) {
        LargeSafeSetOptions o;
        o.steps = 10;
        o.cost = cost;
        o.fixed_generators = reduce(scaled.result.safe_set, 1, ReductionMethod::Pca).generators();
        o.solver.lp.time_limit_seconds = c.time_limit;
        o.solver.log_sum.time_limit_seconds = c.time_limit;
        progress("cop3.20 N=" + std::to_string(N) + " k=10 cost=" + toString(cost));
        r = attempt([&] { return largeZeroTerminal(p, small.result, o); });
      } else {
        r.error = "no alg3.1/alg3.3 set";
      }
      const SolveInfo& s = r.result.solver.last;
      t.rows.push_back({std::to_string(N), std::to_string(2 * N), "cop3.20 k=10 " + toString(cost),
                        r.ok ? timeCell(r) : "error: " + r.error,
                        r.ok ? std::to_string(s.num_variables) + " / " + std::to_string(s.num_constraints) + " / " +
                                   std::to_string(s.num_nonzeros)
                             : "",
                        num(r.peak_mib, 0), r.ok ? "cost " + num(r.result.cost) : ""});
      logRow(t.rows.back());  // the log keeps the row if a later run is killed
    }
  }
  return t;
}

void writeTable(const Table& t, std::ostream& md, const fs::path& dir) {
  md << "## Table " << t.id << ": " << t.title << "\n\n|";
  for (const auto& h : t.header) md << ' ' << h << " |";
  md << "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& r : t.rows) {
    md << "|";
    for (const auto& cell : r) md << ' ' << cell << " |";
    md << "\n";
  }
  for (const auto& n : t.notes) md << "\n" << n << "\n";
  md << "\n";
  std::ofstream csv(dir / ("table_" + t.id + ".csv"));
  auto quote = [](const std::string& s) {
    std::string q = "\"";
    for (const char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (std::size_t i = 0; i < t.header.size(); ++i) csv << (i ? "," : "") << quote(t.header[i]);
  csv << "\n";
  for (const auto& r : t.rows) {
    for (std::size_t i = 0; i < r.size(); ++i) csv << (i ? "," : "") << quote(r[i]);
    csv << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  Context c;
  fs::path out = "report";
  c.examples = fs::path(SAFESET_SOURCE_DIR) / "examples";
  std::string tables = "all";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "table_report: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    // Numbers must parse completely and be positive; anything else is a usage error (exit 2).
    const auto number = [&](const std::string& text) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || !(v > 0.0)) {
        std::cerr << "table_report: " << a << ": expected a positive number, got '" << text << "'\n";
        std::exit(2);
      }
      return v;
    };
    if (a == "--out") out = next();
    else if (a == "--tables") tables = next();
    else if (a == "--max-n") c.max_n = static_cast<int>(number(next()));
    else if (a == "--time-limit") c.time_limit = number(next());
    else if (a == "--scaling-sizes") {
      c.scaling_sizes.clear();
      std::stringstream sizes(next());
      for (std::string n; std::getline(sizes, n, ',');) c.scaling_sizes.push_back(static_cast<int>(number(n)));
    }
    else if (a == "--examples") c.examples = next();
    else {
      std::cerr << "usage: table_report [--out DIR] [--tables 3.2,3.3,3.4,3.5,3.6,3.7,fig3.11,scaling|all] "
                   "[--max-n N] [--examples DIR] [--time-limit S] [--scaling-sizes 10,20,50]\n";
      return a == "--help" ? 0 : 2;
    }
  }
  std::stringstream list(tables);
  for (std::string item; std::getline(list, item, ',');) c.tables.insert(item);
  fs::create_directories(out);
  const Stopwatch start;
  std::vector<Table> done;
  try {
    if (c.wants("3.2")) done.push_back(table32(c));
    if (c.wants("3.3")) done.push_back(table33(c));
    if (c.wants("3.4")) done.push_back(table34(c));
    if (c.wants("3.5")) done.push_back(table35(c));
    if (c.wants("3.6")) done.push_back(table36(c));
    if (c.wants("3.7")) done.push_back(table37(c));
    if (c.wants("fig3.11")) done.push_back(figure311(c));
    if (c.wants("scaling")) done.push_back(scaling(c));
  } catch (const std::exception& e) {
    std::cerr << "table_report: error: " << e.what() << "\n";
    return 1;
  }
  std::ofstream md(out / "tables.md");
  md << "# Dissertation tables reproduced by safeset\n\n"
     << "Generated by `table_report` (bench/tables/table_report.cpp) in " << num(start.seconds(), 1)
     << " s. Times are wall-clock seconds of one run on this machine, total (modelling / solve / "
        "a-posteriori certificate); the "
        "dissertation's times exclude modelling (YALMIP) and were measured with MOSEK on an "
        "i7-1185G7 (Section 2.5). ratio = ours total / dissertation. ≠ marks values that differ by "
        "more than 10 %; docs/tables.md explains them.\n\n";
  for (const Table& t : done) writeTable(t, md, out);
  std::cerr << "table_report: wrote " << (out / "tables.md").string() << " and " << done.size() << " CSV files\n";
  return 0;
}
