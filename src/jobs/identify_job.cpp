#include "safeset/jobs/identify_job.hpp"

#include <charconv>
#include <string>
#include <utility>
#include <vector>

#include "safeset/core/error.hpp"
#include "safeset/synthesis/generator_rules.hpp"

namespace safeset {

namespace {

constexpr const char* kRuleForms = "identity, half_circle:P, half_sphere:P, half_sphere:P:SEED or pairs:M:A-B,C-D,..";

long long parseCount(std::string_view text, std::string_view rule, long long max) {
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < 1 || value > max) {
    throw Error(ErrorCode::InvalidInput, "--generators '" + std::string(rule) + "': '" + std::string(text) +
                                             "' is not an integer in [1, " + std::to_string(max) + "] (forms: " +
                                             kRuleForms + ")");
  }
  return value;
}

}  // namespace

Matrix generatorsFromRule(std::string_view rule, Index nx) {
  if (rule == "identity") return Matrix::Identity(nx, nx);
  const auto colon = rule.find(':');
  const std::string_view name = rule.substr(0, colon);
  const std::string_view rest = colon == std::string_view::npos ? std::string_view() : rule.substr(colon + 1);
  constexpr long long kMaxGenerators = 100000;
  if (name == "half_circle" && colon != std::string_view::npos) {
    require(nx == 2, "--generators half_circle needs n_x = 2, the data have n_x = " + std::to_string(nx));
    return halfCircleGenerators(parseCount(rest, rule, kMaxGenerators));
  }
  if (name == "half_sphere" && colon != std::string_view::npos) {
    const auto second = rest.find(':');
    const long long count = parseCount(rest.substr(0, second), rule, kMaxGenerators);
    const long long seed =
        second == std::string_view::npos ? 1 : parseCount(rest.substr(second + 1), rule, 1LL << 62);
    require(count >= nx, "--generators '" + std::string(rule) + "': need at least n_x = " + std::to_string(nx) +
                             " generators");
    return halfSphereGenerators(nx, count, static_cast<std::uint64_t>(seed));
  }
  if (name == "pairs" && colon != std::string_view::npos) {  // pairs:M:A-B,C-D (1-based states)
    const auto second = rest.find(':');
    require(second != std::string_view::npos, "--generators '" + std::string(rule) + "': expected pairs:M:A-B,C-D,..");
    const long long per_pair = parseCount(rest.substr(0, second), rule, kMaxGenerators);
    std::vector<std::pair<Index, Index>> pairs;
    std::string_view list = rest.substr(second + 1);
    while (!list.empty()) {
      const auto comma = list.find(',');
      const std::string_view item = list.substr(0, comma);
      const auto dash = item.find('-');
      require(dash != std::string_view::npos, "--generators '" + std::string(rule) + "': '" + std::string(item) +
                                                  "' is not a pair A-B of state numbers");
      const long long a = parseCount(item.substr(0, dash), rule, nx), b = parseCount(item.substr(dash + 1), rule, nx);
      pairs.emplace_back(static_cast<Index>(a - 1), static_cast<Index>(b - 1));
      list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
    }
    require(!pairs.empty(), "--generators '" + std::string(rule) + "': no pairs");
    return coupledPairGenerators(nx, pairs, static_cast<Index>(per_pair));
  }
  throw Error(ErrorCode::InvalidInput, "--generators '" + std::string(rule) + "': unknown rule (forms: " + kRuleForms + ")");
}

IdentifyJobResult computeIdentifyJob(const TransitionData& data, const IdentifyJobOptions& options) {
  requireIdentifiableData(data);
  IdentificationOptions id_options;
  id_options.method = options.method;
  if (options.method == IdentificationMethod::Zonotope) {
    require(!options.generators.empty(), "identify: the zonotope method (5.7) needs --generators (forms: " +
                                             std::string(kRuleForms) + ")");
    id_options.generators = generatorsFromRule(options.generators, data.nx());
  } else {
    require(options.generators.empty(), std::string("identify: --generators is used only by --method zonotope, not by ") +
                                            toString(options.method));
  }
  IdentifyJobResult result;
  result.model = identifyModel(data, id_options);
  result.spec = identifiedSpec(result.model, options.dt, options.template_text, options.template_source);
  if (options.method == IdentificationMethod::Zonotope && result.spec.spec.state_constraints) {
    result.model.state_scaling = stateScaling(result.model.W, *result.spec.spec.state_constraints);
  }
  return result;
}

}  // namespace safeset
