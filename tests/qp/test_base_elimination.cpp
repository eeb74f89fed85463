// tests/qp — S1 solved with eq. 4 eliminated (firmware/wbc/base_elimination.hpp) against
// independent references on the original problem: ALGLIB's DENSE-IPM objective, the
// constraints of S1 itself (eq. 4, 10-12 and the torque rows, checked on the recovered x),
// and the solver's own solve of S1 with eq. 4 as equality rows.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "qp/qp_shapes.hpp"
#include "qp_test_util.hpp"
#include "wbc/base_elimination.hpp"

namespace wbc::qp::test {
namespace {

struct Check {
  double eq4 = 0;    ///< worst |A_eq x - b| / max(1, |b|, sum |a x|)
  double ineq = 0;   ///< worst scaled violation of a C row
  double bound = 0;  ///< worst violation of lb <= x <= ub [variable units]
};

Check feasibility(const S1Problem& p, const Eigen::Matrix<Real, kS1Vars, 1>& x) {
  Check c;
  for (int i = 0; i < p.n_eq; ++i) {
    const Real ax = p.A_eq.row(i).dot(x);
    const Real sc =
        std::fmax(1.0, std::fmax(std::fabs(p.b_eq[i]),
                                 (p.A_eq.row(i).cwiseProduct(x.transpose())).cwiseAbs().sum()));
    c.eq4 = std::fmax(c.eq4, std::fabs(ax - p.b_eq[i]) / sc);
  }
  for (int i = 0; i < p.n_ineq; ++i) {
    const Real cx = p.C.row(i).dot(x);
    const Real sc = std::fmax(1.0, (p.C.row(i).cwiseProduct(x.transpose())).cwiseAbs().sum());
    c.ineq = std::fmax(c.ineq, std::fmax(p.c_lo[i] - cx, cx - p.c_hi[i]) / sc);
  }
  for (int j = 0; j < kS1Vars; ++j)
    c.bound = std::fmax(c.bound, std::fmax(p.lb[j] - x[j], x[j] - p.ub[j]));
  return c;
}

void checkInstance(const io::DenseQp& qp, S1rWorkspace& ws_r, S1Workspace& ws_x) {
  SCOPED_TRACE(qp.name);
  S1Problem px;
  ASSERT_TRUE(io::toProblem(qp, px));
  ASSERT_EQ(px.n_eq, kS1MaxEq);
  S1rProblem py;
  BaseElimination e;
  ASSERT_TRUE(eliminateBase(px, py, e));
  S1rResult ry;
  ASSERT_EQ(solve(py, Settings{}, ws_r, ry), Status::kOptimal) << ry.message;
  Eigen::Matrix<Real, kS1Vars, 1> x;
  recoverX(e, ry.x, x);

  // The recovered x is feasible for S1 itself: eq. 4 at round-off, the rest at the
  // solver's 1e-9.
  const Check c = feasibility(px, x);
  EXPECT_LE(c.eq4, 1e-12);
  EXPECT_LE(c.ineq, 1e-9);
  EXPECT_LE(c.bound, 1e-9);

  // Its objective on S1 (computed here from qp's own H and f) is ALGLIB's optimum, and
  // the reduced problem's objective plus the offset is that objective.
  const Eigen::VectorXd xd = x.head(qp.n);
  const double obj = objectiveOf(qp, xd);
  const AlglibResult ref = solveAlglib(qp, "ipm", 1e-10);
  ASSERT_TRUE(ref.ok) << "ALGLIB termination " << ref.termination;
  EXPECT_NEAR(obj, ref.objective, 1e-7 * std::fabs(ref.objective));
  EXPECT_LE(obj, ref.objective + 1e-10 * std::fabs(ref.objective));
  EXPECT_NEAR(ry.objective + e.objective_offset, obj, 1e-9 * std::fmax(1.0, std::fabs(obj)));

  // The same optimum as the solver's solve of S1 with eq. 4 as equality rows.
  S1Result rx;
  ASSERT_EQ(solve(px, Settings{}, ws_x, rx), Status::kOptimal) << rx.message;
  EXPECT_NEAR(rx.objective, obj, 1e-9 * std::fmax(1.0, std::fabs(obj)));
}

TEST(BaseElimination, RecordedHyqInstancesMatchAlglibAndTheEqualityForm) {
  const char* names[] = {"hyq_trot_recorded_4000_stance2",
                         "hyq_trot_recorded_4258_stance3",
                         "hyq_trot_recorded_4260_stance4",
                         "hyq_trot_recorded_4311_stance2",
                         "s1_stand_4feet",
                         "s1_trot_2feet",
                         "s1_trot_touchdown"};
  S1rWorkspace ws_r;
  S1Workspace ws_x;
  for (const char* n : names) {
    io::DenseQp qp;
    std::string err;
    ASSERT_TRUE(io::loadQp(std::string(WBC_QP_DATA_DIR) + "/" + n + ".qp", qp, err)) << err;
    resetWorkspace(ws_r);
    resetWorkspace(ws_x);
    checkInstance(qp, ws_r, ws_x);
  }
}

TEST(BaseElimination, WarmStartedSequenceMatchesAlglib) {
  // A trot and a stand sequence through one warm-started workspace, as in the controller.
  for (bool trot : {true, false}) {
    const auto seq = s1Sequence(trot, 400, 5);
    S1rWorkspace ws_r;
    S1Workspace ws_x;
    for (size_t k = 0; k < seq.size(); k += 20) checkInstance(seq[k], ws_r, ws_x);
  }
}

TEST(BaseElimination, RejectsWhatIsNotS1) {
  io::DenseQp qp;
  std::string err;
  ASSERT_TRUE(io::loadQp(std::string(WBC_QP_DATA_DIR) + "/s1_stand_4feet.qp", qp, err)) << err;
  S1Problem px;
  ASSERT_TRUE(io::toProblem(qp, px));
  S1rProblem py;
  BaseElimination e;
  ASSERT_TRUE(eliminateBase(px, py, e));
  S1Problem bad = px;
  bad.A_eq(2, 2) = -bad.A_eq(2, 2);  // M_bb no longer positive definite
  EXPECT_FALSE(eliminateBase(bad, py, e));
  bad = px;
  bad.A_eq(0, 0) = std::nan("");
  EXPECT_FALSE(eliminateBase(bad, py, e));
  bad = px;
  bad.n_eq = 5;  // eq. 4 is 6 rows
  EXPECT_FALSE(eliminateBase(bad, py, e));
}

}  // namespace
}  // namespace wbc::qp::test
