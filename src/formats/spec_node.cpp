#include "safeset/formats/spec_node.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "safeset/core/error.hpp"

namespace safeset {

namespace {

/// A scalar for a message: at most 40 characters, control characters shown as '?' (keeps the
/// message on one printable line).
std::string quotedText(const std::string& s) {
  constexpr std::size_t kMaxShown = 40;
  std::string shown = s.size() > kMaxShown ? s.substr(0, kMaxShown) + "..." : s;
  for (char& c : shown) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return "'" + shown + "'";
}

std::string typeName(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return node.Tag() == "!" ? "the string " + quotedText(node.Scalar()) : "the scalar " + quotedText(node.Scalar());
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "an unknown node";
}

std::string joinChoices(std::span<const std::string_view> choices) {
  std::string out;
  for (auto c : choices) {
    if (!out.empty()) out += ", ";
    out += std::string(c);
  }
  return out;
}

}  // namespace

SpecNode::SpecNode(YAML::Node root, std::string source)
    : node_(std::move(root)), source_(std::make_shared<const std::string>(std::move(source))) {}

SpecNode::SpecNode(YAML::Node node, std::string path, std::shared_ptr<const std::string> source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {}

void SpecNode::fail(const std::string& problem) const {
  std::string msg;
  if (!source_->empty()) msg += *source_ + ": ";
  msg += path_.empty() ? std::string("(document)") : path_;
  msg += ": " + problem;
  if (node_.IsDefined()) {
    const YAML::Mark mark = node_.Mark();
    if (!mark.is_null()) msg += " (line " + std::to_string(mark.line + 1) + ")";
  }
  // One line: a YAML scalar shown in the message could carry a newline.
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw Error(ErrorCode::InvalidInput, msg);
}

void SpecNode::requireMap() const {
  if (!node_.IsMap()) fail("expected a map, got " + typeName(node_));
}

void SpecNode::requireMapWithKeys(std::span<const std::string_view> allowed) const {
  requireMap();
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail("map keys must be plain names");
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      fail("unknown key " + quotedText(key) + " (allowed: " + joinChoices(allowed) + ")");
    }
    if (!seen.insert(key).second) fail("duplicate key " + quotedText(key));
  }
}

bool SpecNode::has(std::string_view key) const { return find(key).has_value(); }

std::optional<SpecNode> SpecNode::find(std::string_view key) const {
  requireMap();
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) {
      const std::string child = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
      return SpecNode(kv.second, child, source_);
    }
  }
  return std::nullopt;
}

SpecNode SpecNode::at(std::string_view key) const {
  auto child = find(key);
  if (!child) fail("missing required field " + quotedText(std::string(key)));
  return *child;
}

std::vector<std::string> SpecNode::keys() const {
  requireMap();
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

std::size_t SpecNode::size() const {
  if (!node_.IsSequence()) fail("expected a list, got " + typeName(node_));
  return node_.size();
}

SpecNode SpecNode::element(std::size_t i) const {
  if (i >= size()) fail("has no entry " + std::to_string(i));
  return SpecNode(node_[i], path_ + "[" + std::to_string(i) + "]", source_);
}

double SpecNode::numberIn(const std::string& where) const {
  const std::string prefix = where.empty() ? std::string() : where + " ";
  if (!node_.IsScalar()) fail(prefix + "expected a number, got " + typeName(node_));
  const std::string& tag = node_.Tag();
  // "?" = plain scalar; "!" = quoted string. Explicit numeric tags are accepted too.
  if (tag != "?" && tag != "tag:yaml.org,2002:float" && tag != "tag:yaml.org,2002:int") {
    fail(prefix + "expected a number, got " + typeName(node_));
  }
  std::string text = node_.Scalar();
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf") {
    fail(prefix + "is not finite (" + text + "); every number must be finite");
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) fail(prefix + "is out of the range of double: " + quotedText(text));
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    fail(prefix + "is not a number: " + quotedText(text));
  }
  if (!std::isfinite(value)) fail(prefix + "is not finite (" + text + "); every number must be finite");
  return value;
}

double SpecNode::number() const { return numberIn(""); }

long long SpecNode::integer(long long min, long long max) const {
  const double v = number();
  if (v != std::floor(v)) fail("expected an integer, got " + quotedText(node_.Scalar()));
  if (v < static_cast<double>(min) || v > static_cast<double>(max)) {
    fail("must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " +
         node_.Scalar());
  }
  return static_cast<long long>(v);
}

std::string SpecNode::string() const {
  if (!node_.IsScalar()) fail("expected a string, got " + typeName(node_));
  return node_.Scalar();
}

std::string SpecNode::choice(std::initializer_list<std::string_view> choices) const {
  const std::string s = string();
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    fail("must be one of " + joinChoices(std::span<const std::string_view>(choices.begin(), choices.size())) + ", got " + quotedText(s));
  }
  return s;
}

Vector SpecNode::vector(Index expected_size) const {
  if (!node_.IsSequence()) fail("expected a list of numbers, got " + typeName(node_));
  const auto n = static_cast<Index>(node_.size());
  if (expected_size >= 0 && n != expected_size) {
    fail("expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(n));
  }
  if (n == 0) fail("expected a non-empty list of numbers");
  Vector v(n);
  for (Index i = 0; i < n; ++i) {
    SpecNode entry(node_[static_cast<std::size_t>(i)], path_, source_);
    v(i) = entry.numberIn("entry " + std::to_string(i + 1));
  }
  return v;
}

Matrix SpecNode::matrix(Index expected_rows, Index expected_cols) const {
  if (!node_.IsSequence()) fail("expected a matrix (list of rows), got " + typeName(node_));
  const auto rows = static_cast<Index>(node_.size());
  if (rows == 0) fail("expected a non-empty matrix (list of rows)");
  if (expected_rows >= 0 && rows != expected_rows) {
    fail("expected " + std::to_string(expected_rows) + " rows, got " + std::to_string(rows));
  }
  Index cols = expected_cols;
  Matrix m;
  for (Index r = 0; r < rows; ++r) {
    const YAML::Node row = node_[static_cast<std::size_t>(r)];
    if (!row.IsSequence()) {
      fail("row " + std::to_string(r + 1) + " must be a list of numbers, got " + typeName(row) +
           " (a matrix is a list of rows, e.g. [[1, 0], [0, 1]])");
    }
    const auto n = static_cast<Index>(row.size());
    if (cols < 0) cols = n;
    if (n != cols) {
      fail("row " + std::to_string(r + 1) + " has " + std::to_string(n) + " entries, expected " +
           std::to_string(cols));
    }
    if (n == 0) fail("row " + std::to_string(r + 1) + " is empty");
    if (r == 0) m.resize(rows, cols);
    for (Index c = 0; c < cols; ++c) {
      SpecNode entry(row[static_cast<std::size_t>(c)], path_, source_);
      m(r, c) = entry.numberIn("entry (" + std::to_string(r + 1) + ", " + std::to_string(c + 1) + ")");
    }
  }
  return m;
}

Matrix SpecNode::columnList(Index vector_size, std::string_view item) const {
  const std::string what(item);
  if (!node_.IsSequence()) fail("expected a list of " + what + "s (each a list of numbers), got " + typeName(node_));
  const auto count = static_cast<Index>(node_.size());
  Matrix m(vector_size, count);
  for (Index j = 0; j < count; ++j) {
    const YAML::Node v = node_[static_cast<std::size_t>(j)];
    const std::string label = what + " " + std::to_string(j + 1);
    if (!v.IsSequence()) {
      fail(label + " must be a list of " + std::to_string(vector_size) + " numbers, got " + typeName(v) +
           " (each " + what + " is one vector)");
    }
    if (static_cast<Index>(v.size()) != vector_size) {
      fail(label + " has " + std::to_string(v.size()) + " entries, expected " + std::to_string(vector_size) +
           " (each " + what + " is one vector of the set's dimension)");
    }
    for (Index i = 0; i < vector_size; ++i) {
      SpecNode entry(v[static_cast<std::size_t>(i)], path_, source_);
      m(i, j) = entry.numberIn(label + " entry " + std::to_string(i + 1));
    }
  }
  return m;
}

std::vector<std::string> SpecNode::stringList(Index expected_size) const {
  if (!node_.IsSequence()) fail("expected a list of names, got " + typeName(node_));
  const auto n = static_cast<Index>(node_.size());
  if (expected_size >= 0 && n != expected_size) {
    fail("expected " + std::to_string(expected_size) + " names, got " + std::to_string(n));
  }
  if (n == 0) fail("expected a non-empty list of names");
  std::vector<std::string> out;
  for (Index i = 0; i < n; ++i) {
    const YAML::Node e = node_[static_cast<std::size_t>(i)];
    if (!e.IsScalar() || e.Scalar().empty()) {
      fail("entry " + std::to_string(i + 1) + " must be a non-empty name, got " + typeName(e));
    }
    out.push_back(e.Scalar());
  }
  return out;
}

SpecNode parseSpecDocument(const std::string& text, std::string_view source_name) {
  const std::string prefix = source_name.empty() ? std::string() : std::string(source_name) + ": ";
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::string reason = e.msg;
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw Error(ErrorCode::InvalidInput, prefix + "YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                                             ", column " + std::to_string(e.mark.column + 1) + ": " + reason);
  } catch (const YAML::Exception& e) {
    std::string reason = e.what();
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw Error(ErrorCode::InvalidInput, prefix + "cannot parse YAML: " + reason);
  }
  return SpecNode(std::move(root), std::string(source_name));
}

std::string readTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(ErrorCode::IoError, path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::IoError, path + ": cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(ErrorCode::IoError, path + ": read error");
  return buffer.str();
}

void writeTextFileAtomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error(ErrorCode::IoError, path + ": cannot create directory " + target.parent_path().string() + ": " + ec.message());
  }
  if (fs::is_directory(target, ec)) throw Error(ErrorCode::IoError, path + ": is a directory");
  const fs::path partial = fs::path(path + ".part");
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(ErrorCode::IoError, path + ": cannot open file for writing");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      fs::remove(partial, ec);
      throw Error(ErrorCode::IoError, path + ": write failed");
    }
  }
  fs::rename(partial, target, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw Error(ErrorCode::IoError, path + ": cannot rename the written file into place");
  }
}

}  // namespace safeset
