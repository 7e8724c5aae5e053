#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <unistd.h>

#include "safeset/core/error.hpp"
#include "test_support.hpp"
#include "safeset/formats/json_format.hpp"
#include "safeset/formats/spec_node.hpp"

namespace safeset {
namespace {

TEST(JsonFormat, ZonotopeRoundTripIsExact) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Index n = 1 + trial % 4, m = trial % 6;
    Vector c(n);
    Matrix g(n, m);
    for (Index i = 0; i < n; ++i) c(i) = normal(rng) * 1e3;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < m; ++j) g(i, j) = normal(rng) * 1e-7;
    const Zonotope z(c, g);
    const nlohmann::json j = zonotopeToJson(z);
    ASSERT_EQ(j["generators"].size(), static_cast<std::size_t>(m));
    if (m > 0) {
      ASSERT_EQ(j["generators"][0].size(), static_cast<std::size_t>(n));  // each entry one generator
    }
    // Through text, as files are written and read.
    const Zonotope back = zonotopeFromJson(nlohmann::json::parse(j.dump()), "z", n);
    EXPECT_EQ(back.center(), z.center());
    EXPECT_EQ(back.generators(), z.generators());
  }
}

TEST(JsonFormat, GeneratorsAreListOfVectors) {
  Matrix g(2, 3);
  g << 1, 2, 3, 4, 5, 6;
  const nlohmann::json j = zonotopeToJson(Zonotope(Vector::Zero(2), g));
  EXPECT_EQ(j["generators"].dump(), "[[1.0,4.0],[2.0,5.0],[3.0,6.0]]");
  EXPECT_EQ(matrixToJson(g).dump(), "[[1.0,2.0,3.0],[4.0,5.0,6.0]]");
}

TEST(JsonFormat, IntervalPolytopeMatrixRoundTrip) {
  const Interval box(Vector::Constant(3, -1.5), Vector::Constant(3, 2.0));
  const Interval box_back = intervalFromJson(intervalToJson(box), "box", 3);
  EXPECT_EQ(box_back.lower(), box.lower());
  EXPECT_EQ(box_back.upper(), box.upper());
  const HPolytope p = box.toPolytope();
  const HPolytope p_back = polytopeFromJson(polytopeToJson(p), "p", 3);
  EXPECT_EQ(p_back.H(), p.H());
  EXPECT_EQ(p_back.h(), p.h());
  const Matrix m = Matrix::Random(2, 5);
  EXPECT_EQ(matrixFromJson(matrixToJson(m), "m", 2, 5), m);
  const Zonotope point = Zonotope::point(Vector::Ones(2));
  EXPECT_EQ(zonotopeFromJson(zonotopeToJson(point), "pt").numGenerators(), 0);
}

TEST(JsonFormat, MalformedReadsNameThePath) {
  using nlohmann::json;
  EXPECT_NE(test::invalidInputMessage([] { (void)zonotopeFromJson(json::parse(R"({"generators": []})"), "r.json: time_point[2]"); })
                .find("r.json: time_point[2]: missing field 'center'"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] {
              (void)zonotopeFromJson(json::parse(R"({"center": [0, 0], "generators": [[1, 0, 0]]})"), "z");
            }).find("z.generators[0]: expected 2 numbers, got 3"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] {
              (void)zonotopeFromJson(json::parse(R"({"center": [0, "x"], "generators": []})"), "z");
            }).find("z.center: entry 2 is not a number (got string)"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] {
              (void)zonotopeFromJson(json::parse(R"({"center": [0, null], "generators": []})"), "z");
            }).find("z.center: entry 2 is not a number (got null)"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] {
              (void)zonotopeFromJson(json::parse(R"({"center": [0], "generators": [], "extra": 1})"), "z");
            }).find("z: unknown field 'extra'"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] { (void)zonotopeFromJson(json::parse(R"({"center": [0], "generators": 3})"), "z"); })
                .find("z.generators: expected a list"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] { (void)zonotopeFromJson(json::parse(R"({"center": [0, 0], "generators": []})"), "z", 3); })
                .find("z.center: expected 3 numbers, got 2"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] { (void)matrixFromJson(json::parse("[[1, 2], [3]]"), "K"); })
                .find("K: row 2 has 1 entries, expected 2"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] { (void)matrixFromJson(json::parse("[]"), "K"); }).find("K: expected a non-empty matrix"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] { (void)intervalFromJson(json::parse(R"({"lower": [1], "upper": [0]})"), "b"); })
                .find("b: lower[1] exceeds upper[1]"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] { (void)polytopeFromJson(json::parse(R"({"H": [[1, 0]], "h": [1, 2]})"), "p"); })
                .find("p.h: expected 1 numbers, got 2"),
            std::string::npos);
  EXPECT_NE(test::invalidInputMessage([] { (void)parseJson("{\"a\": [1,", "r.json"); }).find("r.json: JSON syntax error"),
            std::string::npos);
}

TEST(JsonFormat, TextFilesAreWrittenAtomically) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("safeset_atomic_test_" + std::to_string(::getpid()));
  const std::string path = (dir / "a" / "b.txt").string();
  writeTextFileAtomically(path, "first\n");  // creates the missing directories
  EXPECT_EQ(readTextFile(path), "first\n");
  writeTextFileAtomically(path, "second");  // replaces
  EXPECT_EQ(readTextFile(path), "second");
  EXPECT_FALSE(fs::exists(path + ".part"));
  try {
    writeTextFileAtomically((dir / "a").string(), "x");
    ADD_FAILURE() << "a directory was overwritten";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
    EXPECT_EQ(std::string(e.what()), (dir / "a").string() + ": is a directory");
  }
  fs::remove_all(dir);
}

TEST(JsonFormat, WriteAndReadFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("safeset_io_test_" + std::to_string(::getpid()));
  const std::string path = (dir / "nested" / "out.json").string();
  const Matrix g = Matrix::Random(3, 4) * 1e-5;
  nlohmann::json j = {{"set", zonotopeToJson(Zonotope(Vector::Random(3), g))},
                      {"point", zonotopeToJson(Zonotope::point(Vector::Ones(2)))},
                      {"empty", nlohmann::json::object()},
                      {"list", {1, "two", nullptr, true, {{"k", {3.5, -1e-300}}}}},
                      {"name", "quote \" and newline \n"}};
  writeJsonFile(j, path);  // creates the missing directories
  EXPECT_FALSE(fs::exists(path + ".part"));
  const nlohmann::json back = readJsonFile(path);
  EXPECT_EQ(back, j);  // exact, including doubles
  writeJsonFile(j, path, -1);
  EXPECT_EQ(readJsonFile(path), j);
  try {
    (void)readJsonFile((dir / "missing.json").string());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
  }
  try {
    writeJsonFile(j, dir.string());  // a directory
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace safeset
