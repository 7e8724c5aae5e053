// Training-data CSV of `safeset identify`: header names, any column order, errors with line numbers.
#include "safeset/formats/transition_csv.hpp"

#include <gtest/gtest.h>

#include <string>

#include "safeset/core/error.hpp"

namespace safeset {
namespace {

void expectCsvError(const std::string& text, const std::string& fragment) {
  try {
    (void)parseTransitionCsv(text, "d.csv");
    FAIL() << "accepted: " << text;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(TransitionCsv, ReadsColumnsInAnyOrder) {
  const TransitionData d = parseTransitionCsv(
      "x2_next, u1 ,x1,x2,x1_next\r\n"
      "4,3,1,2,5\r\n"
      "\n"
      " -4e-1 ,+3.5,1.25,-2,0\n\n",
      "d.csv");
  ASSERT_EQ(d.nx(), 2);
  ASSERT_EQ(d.nu(), 1);
  ASSERT_EQ(d.numSamples(), 2);
  EXPECT_EQ(d.x(0, 0), 1);
  EXPECT_EQ(d.x(1, 0), 2);
  EXPECT_EQ(d.u(0, 0), 3);
  EXPECT_EQ(d.x_next(1, 0), 4);
  EXPECT_EQ(d.x_next(0, 0), 5);
  EXPECT_EQ(d.x_next(1, 1), -0.4);
  EXPECT_EQ(d.u(0, 1), 3.5);
}

TEST(TransitionCsv, RoundTripsExactly) {
  TransitionData d{Matrix::Random(3, 7), Matrix::Random(2, 7), Matrix::Random(3, 7)};
  d.x(0, 0) = 1.0 / 3.0;
  const TransitionData back = parseTransitionCsv(transitionCsv(d), "round trip");
  EXPECT_EQ(back.x, d.x);
  EXPECT_EQ(back.u, d.u);
  EXPECT_EQ(back.x_next, d.x_next);
}

TEST(TransitionCsv, RejectsMalformedFiles) {
  expectCsvError("", "empty file");
  expectCsvError("x1,u1,x1_next\n", "no samples");
  expectCsvError("x1,u1,y1\n1,2,3\n", "'y1' is not a column name");
  expectCsvError("x1,u1,x0_next\n1,2,3\n", "'x0_next' is not a column name");
  expectCsvError("x1,u1,x1,x1_next\n1,2,3,4\n", "duplicate column x1");
  expectCsvError("x1,x3,u1,x1_next,x2_next,x3_next\n1,2,3,4,5,6\n", "missing column x2");
  expectCsvError("x1,x2,u1,x1_next\n1,2,3,4\n", "missing column x2_next");
  expectCsvError("x1,x1_next\n1,2\n", "no input columns");
  expectCsvError("x1,u1,x1_next\n1,2,3\n4,5\n", "line 3: has 2 fields, the header has 3");
  expectCsvError("x1,u1,x1_next\n1,2,3,\n", "line 2: has 4 fields");
  expectCsvError("x1,u1,x1_next\n1,abc,3\n", "line 2: column u1: 'abc' is not a finite number");
  expectCsvError("x1,u1,x1_next\n1,nan,3\n", "'nan' is not a finite number");
  expectCsvError("x1,u1,x1_next\n1,inf,3\n", "'inf' is not a finite number");
  expectCsvError("x1,u1,x1_next\n1,1e400,3\n", "'1e400' is not a finite number");
  expectCsvError("x1,u1,x1_next\n1,,3\n", "'' is not a finite number");
  expectCsvError("x1,u1,x1_next\n1,2 3,3\n", "'2 3' is not a finite number");
}

TEST(TransitionCsv, MissingFileIsAnIoError) {
  try {
    (void)loadTransitionCsv("/nonexistent/d.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::IoError);
  }
}

}  // namespace
}  // namespace safeset
