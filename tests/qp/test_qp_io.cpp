// tests/qp — the plain-text instance format: round trip, and malformed files are
// rejected with "file:line: message".
#include <gtest/gtest.h>

#include "qp_test_util.hpp"

namespace wbc::qp::test {
namespace {

TEST(QpIo, RoundTripIsExact) {
  std::mt19937_64 rng(31);
  io::DenseQp qp = randomQp(rng, {7, 2, 5, 0.6, 0.2, 0.5, 3.0});
  qp.name = "rt";
  qp.expect_status = "optimal";
  qp.expect_objective = -1.25;
  const std::string text = io::formatQp(qp);
  io::DenseQp back;
  std::string err;
  ASSERT_TRUE(io::parseQp(text, "mem", back, err)) << err;
  EXPECT_EQ(back.n, qp.n);
  EXPECT_EQ(back.H, qp.H);
  EXPECT_EQ(back.f, qp.f);
  EXPECT_EQ(back.A_eq, qp.A_eq);
  EXPECT_EQ(back.b_eq, qp.b_eq);
  EXPECT_EQ(back.C, qp.C);
  EXPECT_EQ(back.c_lo, qp.c_lo);
  EXPECT_EQ(back.c_hi, qp.c_hi);
  EXPECT_EQ(back.lb, qp.lb);
  EXPECT_EQ(back.ub, qp.ub);
  EXPECT_EQ(back.expect_status, "optimal");
  EXPECT_EQ(back.expect_objective, -1.25);
  EXPECT_EQ(back.name, "rt");
}

TEST(QpIo, MinimalFileDefaults) {
  io::DenseQp qp;
  std::string err;
  ASSERT_TRUE(io::parseQp("wbcqp 1\n# tiny\nn 2\nH 1 0 0 1\nf -1 -1\nend\n", "m", qp, err)) << err;
  EXPECT_EQ(qp.n_eq, 0);
  EXPECT_TRUE(std::isinf(qp.lb[0]) && qp.lb[0] < 0);
  Workspace<2, 0, 0> ws;
  const auto s = solveDense<2, 0, 0>(qp, ws);
  EXPECT_EQ(s.res.status, Status::kOptimal);
  EXPECT_NEAR(s.res.x(0), 1.0, 1e-14);
}

struct BadCase {
  const char* text;
  const char* expect;  // substring of the error, including the line number
};

TEST(QpIo, MalformedFilesNameFileAndLine) {
  const BadCase cases[] = {
      {"hello\n", "bad.qp:1: expected header"},
      {"wbcqp 2\n", "bad.qp:1: unsupported format version"},
      {"wbcqp 1\nH 1\n", "bad.qp:2: 'H' before 'n'"},
      {"wbcqp 1\nn 2\nH 1 0\n0 x\nend\n", "bad.qp:4: H: bad number 'x'"},
      {"wbcqp 1\nn 2\nH 1 0 0 1\nbogus 3\nend\n", "bad.qp:4: unknown keyword 'bogus'"},
      {"wbcqp 1\nn 2\nH 1 0 0 1\n", "missing 'end'"},
      {"wbcqp 1\nn 2\nf 1 2\nend\n", "missing 'H'"},
      {"wbcqp 1\nn -3\n", "bad.qp:2: bad integer '-3'"},
      {"wbcqp 1\nn 2\nn_eq 1\nH 1 0 0 1\nend\n", "A_eq/b_eq missing"},
      {"wbcqp 1\nn 2\nH 1 0 0 1\nlb 0\n", "lb: expected 2 numbers"},
      {"wbcqp 1\nn 2\nH 1 0 0 1\nend\nf 1 1\n", "bad.qp:5: text after 'end'"},
  };
  for (const auto& c : cases) {
    io::DenseQp qp;
    std::string err;
    EXPECT_FALSE(io::parseQp(c.text, "bad.qp", qp, err)) << c.text;
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got '" << err << "' for:\n" << c.text;
  }
}

TEST(QpIo, MissingFile) {
  io::DenseQp qp;
  std::string err;
  EXPECT_FALSE(io::loadQp("/nonexistent/x.qp", qp, err));
  EXPECT_NE(err.find("/nonexistent/x.qp"), std::string::npos);
}

TEST(QpIo, NanAndInfTokensReachTheSolver) {
  io::DenseQp qp;
  std::string err;
  ASSERT_TRUE(
      io::parseQp("wbcqp 1\nn 2\nH 1 0 0 1\nf nan 0\nlb -inf 0\nub inf 1\nend\n", "m", qp, err))
      << err;
  Workspace<2, 0, 0> ws;
  const auto s = solveDense<2, 0, 0>(qp, ws);
  EXPECT_EQ(s.res.status, Status::kInvalidInput);
}

}  // namespace
}  // namespace wbc::qp::test
