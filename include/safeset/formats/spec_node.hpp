#pragma once
/// A YAML node together with its field path ("system.A", "constraints.state.lower") and the
/// name of the file it came from, with strict readers for the value types of a spec. Every
/// reader throws Error(InvalidInput) with one line naming the source, the full field path and
/// the problem, e.g.
///   "spec.yaml: system.A: row 2 has 3 entries, expected 2 (line 4)".
/// Used by the spec parser (spec.hpp) and by parsers of later sections (e.g. `synthesis:`),
/// so that every section reports errors the same way.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "safeset/core/linalg.hpp"

namespace safeset {

class SpecNode {
 public:
  /// The document root. `source` names the file in messages (may be empty).
  SpecNode(YAML::Node root, std::string source);

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& source() const { return *source_; }
  [[nodiscard]] const YAML::Node& yaml() const { return node_; }

  /// Throws InvalidInput "<source>: <path>: <problem> (line L)".
  [[noreturn]] void fail(const std::string& problem) const;

  [[nodiscard]] bool isMap() const { return node_.IsMap(); }
  [[nodiscard]] bool isSequence() const { return node_.IsSequence(); }
  [[nodiscard]] bool isNull() const { return !node_.IsDefined() || node_.IsNull(); }

  /// Requires a map whose keys are all in `allowed` (unknown keys are typos, never ignored)
  /// and unique.
  void requireMapWithKeys(std::span<const std::string_view> allowed) const;
  void requireMapWithKeys(std::initializer_list<std::string_view> allowed) const {
    requireMapWithKeys(std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }
  /// Requires a map (keys not checked).
  void requireMap() const;
  /// True if this map has `key` (precondition: map).
  [[nodiscard]] bool has(std::string_view key) const;
  /// The child `key`; throws "missing required field" if absent.
  [[nodiscard]] SpecNode at(std::string_view key) const;
  /// The child `key`, or nothing if absent.
  [[nodiscard]] std::optional<SpecNode> find(std::string_view key) const;
  /// The keys of this map in document order.
  [[nodiscard]] std::vector<std::string> keys() const;

  /// Sequence access: size and element i (path gets "[i]", 0-based as in the document's list).
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] SpecNode element(std::size_t i) const;

  /// A plain (unquoted) finite number. Quoted strings, '.nan', '.inf', overflow are rejected.
  [[nodiscard]] double number() const;
  /// An integer in [min, max].
  [[nodiscard]] long long integer(long long min, long long max) const;
  /// A string scalar (quoted or plain).
  [[nodiscard]] std::string string() const;
  /// One of `choices` (exact match).
  [[nodiscard]] std::string choice(std::initializer_list<std::string_view> choices) const;
  /// A list of finite numbers; `expected_size` < 0 accepts any non-zero length.
  [[nodiscard]] Vector vector(Index expected_size = -1) const;
  /// A matrix given as a list of rows, each a list of finite numbers. Negative expected sizes
  /// accept any (non-zero) size; rows must all have the same length.
  [[nodiscard]] Matrix matrix(Index expected_rows = -1, Index expected_cols = -1) const;
  /// A list of vectors of length `vector_size` each (possibly empty), returned as the columns
  /// of a vector_size × count matrix. `item` names an element in messages ("generator").
  [[nodiscard]] Matrix columnList(Index vector_size, std::string_view item) const;
  /// A list of `expected_size` non-empty strings (expected_size < 0: any non-zero length).
  [[nodiscard]] std::vector<std::string> stringList(Index expected_size = -1) const;

 private:
  SpecNode(YAML::Node node, std::string path, std::shared_ptr<const std::string> source);
  [[nodiscard]] double numberIn(const std::string& where) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::string> source_;
};

/// Parses YAML (or JSON, which is YAML flow syntax) text into the root node; syntax errors are
/// InvalidInput "<source>: YAML syntax error at line L, column C: <reason>".
[[nodiscard]] SpecNode parseSpecDocument(const std::string& text, std::string_view source_name);

/// Reads a whole text file; ErrorCode::IoError if it cannot be read.
[[nodiscard]] std::string readTextFile(const std::string& path);

/// Writes `text` to the file `path` atomically: missing parent directories are created, the
/// text goes to "<path>.part", which is then renamed to `path`, so a failure never leaves a
/// truncated file (nor the partial one). ErrorCode::IoError, naming `path`, on failure.
void writeTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace safeset
