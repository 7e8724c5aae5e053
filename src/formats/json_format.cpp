#include "safeset/formats/json_format.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "safeset/core/error.hpp"
#include "safeset/formats/spec_node.hpp"

namespace safeset {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw Error(ErrorCode::InvalidInput, path + ": " + problem);
}

std::string typeName(const nlohmann::json& j) { return std::string(j.type_name()); }

double numberAt(const nlohmann::json& j, const std::string& path, const std::string& where) {
  if (!j.is_number()) fail(path, where + " is not a number (got " + typeName(j) + ")");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, where + " is not finite");
  return v;
}

const nlohmann::json& member(const nlohmann::json& j, const std::string& path, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) fail(path, std::string("missing field '") + key + "'");
  return *it;
}

void requireObjectWithKeys(const nlohmann::json& j, const std::string& path,
                           std::initializer_list<std::string_view> allowed) {
  if (!j.is_object()) fail(path, "expected an object, got " + typeName(j));
  for (const auto& item : j.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      fail(path, "unknown field '" + item.key() + "'");
    }
  }
}

bool isFlatArray(const nlohmann::json& j) {
  return std::all_of(j.begin(), j.end(), [](const nlohmann::json& e) { return e.is_primitive(); });
}

/// Indented output with arrays of numbers (vectors, matrix rows, generators) on one line each:
/// about half the size of nlohmann's indented dump and still readable.
void dumpReadable(const nlohmann::json& j, int indent, int depth, std::string& out) {
  const auto pad = [&](int d) { out.append(static_cast<std::size_t>(indent * d), ' '); };
  const auto dumpLeaf = [&](const nlohmann::json& leaf) {
    out += leaf.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  };
  if (j.is_array() && !j.empty() && !isFlatArray(j)) {
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      pad(depth + 1);
      dumpReadable(j[i], indent, depth + 1, out);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    pad(depth);
    out += "]";
  } else if (j.is_object() && !j.empty()) {
    out += "{\n";
    std::size_t i = 0;
    for (const auto& item : j.items()) {
      pad(depth + 1);
      dumpLeaf(nlohmann::json(item.key()));
      out += ": ";
      dumpReadable(item.value(), indent, depth + 1, out);
      out += ++i < j.size() ? ",\n" : "\n";
    }
    pad(depth);
    out += "}";
  } else if (j.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i > 0) out += ", ";
      dumpLeaf(j[i]);
    }
    out += "]";
  } else {
    dumpLeaf(j);
  }
}

}  // namespace

nlohmann::json vectorToJson(const Vector& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

nlohmann::json matrixToJson(const Matrix& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Index r = 0; r < m.rows(); ++r) j.push_back(vectorToJson(m.row(r).transpose()));
  return j;
}

nlohmann::json zonotopeToJson(const Zonotope& z) {
  nlohmann::json generators = nlohmann::json::array();
  for (Index g = 0; g < z.numGenerators(); ++g) generators.push_back(vectorToJson(z.generators().col(g)));
  return {{"center", vectorToJson(z.center())}, {"generators", std::move(generators)}};
}

nlohmann::json intervalToJson(const Interval& box) {
  return {{"lower", vectorToJson(box.lower())}, {"upper", vectorToJson(box.upper())}};
}

nlohmann::json polytopeToJson(const HPolytope& p) {
  return {{"H", matrixToJson(p.H())}, {"h", vectorToJson(p.h())}};
}

Vector vectorFromJson(const nlohmann::json& j, const std::string& path, Index expected_size) {
  if (!j.is_array()) fail(path, "expected a list of numbers, got " + typeName(j));
  const auto n = static_cast<Index>(j.size());
  if (expected_size >= 0 && n != expected_size) {
    fail(path, "expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(n));
  }
  if (n == 0) fail(path, "expected a non-empty list of numbers");
  Vector v(n);
  for (Index i = 0; i < n; ++i) v(i) = numberAt(j[static_cast<std::size_t>(i)], path, "entry " + std::to_string(i + 1));
  return v;
}

Matrix matrixFromJson(const nlohmann::json& j, const std::string& path, Index expected_rows, Index expected_cols) {
  if (!j.is_array()) fail(path, "expected a matrix (list of rows), got " + typeName(j));
  const auto rows = static_cast<Index>(j.size());
  if (rows == 0) fail(path, "expected a non-empty matrix");
  if (expected_rows >= 0 && rows != expected_rows) {
    fail(path, "expected " + std::to_string(expected_rows) + " rows, got " + std::to_string(rows));
  }
  Index cols = expected_cols;
  Matrix m;
  for (Index r = 0; r < rows; ++r) {
    const nlohmann::json& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array()) fail(path, "row " + std::to_string(r + 1) + " is not a list");
    const auto n = static_cast<Index>(row.size());
    if (cols < 0) cols = n;
    if (n != cols || n == 0) {
      fail(path, "row " + std::to_string(r + 1) + " has " + std::to_string(n) + " entries, expected " +
                     std::to_string(std::max<Index>(cols, 1)));
    }
    if (r == 0) m.resize(rows, cols);
    for (Index c = 0; c < cols; ++c) {
      m(r, c) = numberAt(row[static_cast<std::size_t>(c)], path,
                         "entry (" + std::to_string(r + 1) + ", " + std::to_string(c + 1) + ")");
    }
  }
  return m;
}

Zonotope zonotopeFromJson(const nlohmann::json& j, const std::string& path, Index expected_dim) {
  requireObjectWithKeys(j, path, {"center", "generators"});
  Vector center = vectorFromJson(member(j, path, "center"), path + ".center", expected_dim);
  const Index n = center.size();
  const nlohmann::json& gens = member(j, path, "generators");
  const std::string gpath = path + ".generators";
  if (!gens.is_array()) fail(gpath, "expected a list of generator vectors, got " + typeName(gens));
  Matrix g(n, static_cast<Index>(gens.size()));
  for (Index k = 0; k < g.cols(); ++k) {
    g.col(k) = vectorFromJson(gens[static_cast<std::size_t>(k)], gpath + "[" + std::to_string(k) + "]", n);
  }
  return Zonotope(std::move(center), std::move(g));
}

Interval intervalFromJson(const nlohmann::json& j, const std::string& path, Index expected_dim) {
  requireObjectWithKeys(j, path, {"lower", "upper"});
  Vector lower = vectorFromJson(member(j, path, "lower"), path + ".lower", expected_dim);
  Vector upper = vectorFromJson(member(j, path, "upper"), path + ".upper", lower.size());
  for (Index i = 0; i < lower.size(); ++i) {
    if (lower(i) > upper(i)) fail(path, "lower[" + std::to_string(i + 1) + "] exceeds upper[" + std::to_string(i + 1) + "]");
  }
  return Interval(std::move(lower), std::move(upper));
}

HPolytope polytopeFromJson(const nlohmann::json& j, const std::string& path, Index expected_dim) {
  requireObjectWithKeys(j, path, {"H", "h"});
  Matrix H = matrixFromJson(member(j, path, "H"), path + ".H", -1, expected_dim);
  Vector h = vectorFromJson(member(j, path, "h"), path + ".h", H.rows());
  return HPolytope(std::move(H), std::move(h));
}

nlohmann::json parseJson(const std::string& text, std::string_view source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string reason = e.what();
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw Error(ErrorCode::InvalidInput, std::string(source) + ": JSON syntax error at byte " +
                                             std::to_string(e.byte) + ": " + reason);
  }
}

nlohmann::json readJsonFile(const std::string& path) { return parseJson(readTextFile(path), path); }

void writeJsonFile(const nlohmann::json& j, const std::string& path, int indent) {
  std::string text;
  if (indent < 0) {
    text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } else {
    dumpReadable(j, indent, 0, text);
  }
  text += "\n";
  if (path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw Error(ErrorCode::IoError, "cannot write to standard output");
    return;
  }
  writeTextFileAtomically(path, text);
}

}  // namespace safeset
