#include "safeset/formats/identified_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "safeset/core/error.hpp"
#include "safeset/formats/spec_node.hpp"

namespace safeset {

namespace {

// The shortest decimal that reads back as the same double (std::to_chars), emitted as a plain
// scalar: exact like 17 digits, but 0.1 stays "0.1".
std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

void emitRow(YAML::Emitter& out, const Eigen::Ref<const Vector>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Index i = 0; i < v.size(); ++i) out << shortest(v[i]);
  out << YAML::EndSeq;
}

void emitMatrix(YAML::Emitter& out, const Matrix& m) {
  out << YAML::BeginSeq;
  for (Index r = 0; r < m.rows(); ++r) emitRow(out, m.row(r).transpose());
  out << YAML::EndSeq;
}

std::string headerComment(const IdentifiedModel& model) {
  char buffer[400];
  std::snprintf(buffer, sizeof buffer,
                "# Identified by safeset identify: method %s %s, %lld samples, %lld generators of W_D.\n"
                "# Conformance (5.3) re-checked: max parameter norm %.17g (margin %.3g, tolerance %.3g).\n",
                toString(model.method), reference(model.method), static_cast<long long>(model.conformance.samples),
                static_cast<long long>(model.W.numGenerators()), model.conformance.max_parameter_norm,
                model.conformance.margin(), model.conformance.tolerance);
  std::string text = buffer;
  if (model.volume) {
    std::snprintf(buffer, sizeof buffer, "# Volume of W_D: %.6g.\n", *model.volume);
    text += buffer;
  }
  return text;
}

}  // namespace

IdentifiedSpec identifiedSpec(const IdentifiedModel& model, double dt, const std::string& template_text,
                              std::string_view template_source) {
  require(std::isfinite(dt) && dt > 0.0, "identify: dt must be a finite number > 0");
  const Index nx = model.A_D.rows();
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "system" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "time" << YAML::Value << "discrete";
  out << YAML::Key << "A" << YAML::Value;
  emitMatrix(out, model.A_D);
  out << YAML::Key << "B" << YAML::Value;
  emitMatrix(out, model.B_D);
  out << YAML::Key << "E" << YAML::Value;
  emitMatrix(out, Matrix::Identity(nx, nx));
  out << YAML::Key << "dt" << YAML::Value << shortest(dt);
  out << YAML::EndMap;
  out << YAML::Key << "disturbance" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "center" << YAML::Value;
  emitRow(out, model.W.center());
  out << YAML::Key << "generators" << YAML::Value << YAML::BeginSeq;
  for (Index j = 0; j < model.W.numGenerators(); ++j) emitRow(out, model.W.generators().col(j));
  out << YAML::EndSeq << YAML::EndMap;

  const std::string source = template_text.empty() ? std::string("identified spec") : std::string(template_source);
  if (!template_text.empty()) {
    const SpecNode root = parseSpecDocument(template_text, template_source);
    if (!root.isNull()) {
      root.requireMap();
      for (const std::string& key : root.keys()) {
        if (key == "system" || key == "disturbance") {
          root.at(key).fail("is written by identify from the data; remove it from the template");
        }
        out << YAML::Key << key << YAML::Value << root.yaml()[key];
      }
    }
  }
  out << YAML::EndMap;
  if (!out.good()) throw Error(ErrorCode::Internal, std::string("identify: YAML emitter: ") + out.GetLastError());

  IdentifiedSpec result;
  result.text = headerComment(model) + out.c_str() + "\n";
  result.spec = parseSpec(result.text, source);
  return result;
}

}  // namespace safeset
