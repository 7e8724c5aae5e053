#include "safeset/formats/filter_design_json.hpp"

#include <nlohmann/json.hpp>

#include <string>

#include "safeset/core/error.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/synth_result.hpp"
#include "safeset/reach/sampled_model.hpp"

namespace safeset {

namespace {

constexpr const char* kFormat = "safeset-filter-design";
constexpr const char* kModelFormat = "safeset-filter";
constexpr int kVersion = 1;

const nlohmann::json& field(const nlohmann::json& j, const std::string& source, const char* name) {
  if (!j.contains(name)) throw Error(ErrorCode::InvalidInput, source + ": missing field '" + name + "'");
  return j.at(name);
}

}  // namespace

nlohmann::json filterDesignToJson(const FilterDesign& design) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["steps"] = design.steps;
  j["erased_generators"] = design.erased_generators;
  j["fixed_generators"] = matrixToJson(design.fixed_generators.transpose());
  j["G_P"] = matrixToJson(design.G_P);
  j["G_P_inverse"] = design.G_P_inverse ? matrixToJson(*design.G_P_inverse) : nlohmann::json(nullptr);
  j["c_P_offset"] = vectorToJson(design.c_P_offset);
  j["recurrent"] = safeSetResultToJson(design.recurrent);
  j["safe_set"] = safeSetResultToJson(design.safe_set);
  return j;
}

FilterDesign filterDesignFromJson(const nlohmann::json& j, const std::string& source) {
  require(j.is_object(), source + ": not a JSON object");
  const nlohmann::json& format = field(j, source, "format");
  require(format.is_string() && format.get<std::string>() == kFormat,
          source + ": format: expected \"" + kFormat + "\"");
  const nlohmann::json& version = field(j, source, "version");
  require(version.is_number_integer() && version.get<int>() == kVersion,
          source + ": version: expected " + std::to_string(kVersion));
  FilterDesign design;
  design.safe_set = safeSetResultFromJson(field(j, source, "safe_set"), source + ": safe_set");
  const Index nx = design.safe_set.safe_set.dim();
  design.recurrent = safeSetResultFromJson(field(j, source, "recurrent"), source + ": recurrent", nx);
  const nlohmann::json& steps = field(j, source, "steps");
  require(steps.is_number_integer() && steps.get<long long>() >= 1 && steps.get<long long>() <= 1000000,
          source + ": steps: expected an integer >= 1");
  design.steps = steps.get<int>();
  const nlohmann::json& erased = field(j, source, "erased_generators");
  require(erased.is_number_integer() && erased.get<long long>() >= 0,
          source + ": erased_generators: expected an integer >= 0");
  design.erased_generators = erased.get<Index>();
  design.fixed_generators = matrixFromJson(field(j, source, "fixed_generators"), source + ": fixed_generators", -1, nx)
                                .transpose();
  design.G_P = matrixFromJson(field(j, source, "G_P"), source + ": G_P", nx);
  const nlohmann::json& inverse = field(j, source, "G_P_inverse");
  if (!inverse.is_null()) design.G_P_inverse = matrixFromJson(inverse, source + ": G_P_inverse", nx, nx);
  design.c_P_offset = vectorFromJson(field(j, source, "c_P_offset"), source + ": c_P_offset", nx);
  return design;
}

nlohmann::json filterModelToJson(const FilterModel& model) {
  const SafeSetProblem& p = model.problem;
  nlohmann::json j;
  j["format"] = kModelFormat;
  j["version"] = kVersion;
  j["model"] = {{"dt", p.model.system.dt},
                {"A_D", matrixToJson(p.model.A_D)},
                {"B_D", matrixToJson(p.model.B_D)},
                {"W_D", zonotopeToJson(p.model.disturbance)}};
  j["state_constraints"] = polytopeToJson(p.state_constraints);
  j["input_constraints"] = polytopeToJson(p.input_constraints);
  j["K"] = matrixToJson(p.K);
  j["design"] = filterDesignToJson(model.design);
  return j;
}

FilterModel filterModelFromJson(const nlohmann::json& j, const std::string& source) {
  require(j.is_object(), source + ": not a JSON object");
  const nlohmann::json& format = field(j, source, "format");
  require(format.is_string() && format.get<std::string>() == kModelFormat,
          source + ": format: expected \"" + kModelFormat + "\"");
  const nlohmann::json& version = field(j, source, "version");
  require(version.is_number_integer() && version.get<int>() == kVersion,
          source + ": version: expected " + std::to_string(kVersion));
  const nlohmann::json& m = field(j, source, "model");
  const std::string mp = source + ": model";
  const Matrix A = matrixFromJson(field(m, mp, "A_D"), mp + ": A_D");
  require(A.rows() == A.cols() && A.rows() >= 1, mp + ": A_D: expected a square matrix");
  const Index nx = A.rows();
  const Matrix B = matrixFromJson(field(m, mp, "B_D"), mp + ": B_D", nx);
  const Zonotope W = zonotopeFromJson(field(m, mp, "W_D"), mp + ": W_D", nx);
  const nlohmann::json& dt = field(m, mp, "dt");
  require(dt.is_number() && dt.get<double>() > 0.0, mp + ": dt: expected a number > 0");
  const LinearSystem system{TimeDomain::Discrete, A, B, Matrix::Identity(nx, nx), dt.get<double>()};
  FilterModel out;
  out.problem.model = discretize(system, W);
  out.problem.state_constraints =
      polytopeFromJson(field(j, source, "state_constraints"), source + ": state_constraints", nx);
  out.problem.input_constraints =
      polytopeFromJson(field(j, source, "input_constraints"), source + ": input_constraints", B.cols());
  out.problem.K = matrixFromJson(field(j, source, "K"), source + ": K", B.cols(), nx);
  out.design = filterDesignFromJson(field(j, source, "design"), source + ": design");
  require(out.design.safe_set.safe_set.dim() == nx, source + ": design: the safe set does not match n_x");
  require(out.design.safe_set.certificate.holds, source + ": design: the safe set's certificate does not hold");
  return out;
}

}  // namespace safeset
