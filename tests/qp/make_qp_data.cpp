// tests/qp — host program that (re)writes the instance files in tests/data/qp.
// Usage: qp_make_data <dir>. The expected objective stored in each optimal file comes
// from ALGLIB (independent of the solver under test).
#include <cstdio>
#include <string>

#include "qp_test_util.hpp"

using namespace wbc::qp;

namespace {

bool save(const std::string& dir, io::DenseQp qp, const std::string& name,
          const std::string& expect) {
  qp.name = name;
  qp.expect_status = expect;
  if (expect == "optimal") {
    const auto ref = test::solveAlglib(qp, "ipm", 1e-10);
    if (!ref.ok) {
      std::fprintf(stderr, "%s: ALGLIB failed (%d)\n", name.c_str(), ref.termination);
      return false;
    }
    qp.expect_objective = ref.objective;
  }
  std::string err;
  if (!io::saveQp(dir + "/" + name + ".qp", qp, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return false;
  }
  std::printf("wrote %s/%s.qp (%s)\n", dir.c_str(), name.c_str(), expect.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const auto trot = test::s1Sequence(true, 600, 1);
  const auto stand = test::s1Sequence(false, 200, 1);
  bool ok = true;
  ok &= save(dir, trot[100], "s1_trot_2feet", "optimal");      // LF+RH stance
  ok &= save(dir, trot[252], "s1_trot_touchdown", "optimal");  // 4 feet, just after switch
  ok &= save(dir, stand[150], "s1_stand_4feet", "optimal");

  // S3 level 3 (eq. 13/14): postural cost + lambda, equalities = eq. 4 + the contact and
  // orientation rows of the levels above at their optimum, plus two rows that are exact
  // linear combinations of others (dependent, must be dropped).
  {
    io::DenseQp qp = trot[100];
    Workspace<30, 6, 16> ws;
    Problem<30, 6, 16> p;
    io::toProblem(qp, p);
    Result<30, 6, 16> r;
    solve(p, Settings{}, ws, r);
    const int n = 30;
    // Keep only postural + regulariser in the cost.
    for (int i = 0; i < n * n; ++i) qp.H[i] = 0;
    for (int i = 0; i < n; ++i) {
      qp.H[i * n + i] = (i >= 6 && i < 18 ? 1.0 : 0.0) + 1e-6;
      qp.f[i] = i >= 6 && i < 18 ? -10.0 * std::sin(0.3 * i) : 0.0;
    }
    auto addRow = [&](const std::vector<double>& a) {
      double b = 0;
      for (int j = 0; j < n; ++j) b += a[j] * r.x(j);
      qp.A_eq.insert(qp.A_eq.end(), a.begin(), a.end());
      qp.b_eq.push_back(b);
      ++qp.n_eq;
    };
    // "Contact" rows: six generic qdd rows; orientation rows: unit rows on qdd 3..5.
    std::mt19937_64 rng(5);
    std::normal_distribution<double> N01(0, 1);
    std::vector<std::vector<double>> rows;
    for (int k = 0; k < 6; ++k) {
      std::vector<double> a(n, 0.0);
      for (int j = 0; j < 18; ++j) a[j] = N01(rng);
      rows.push_back(a);
    }
    for (int k = 0; k < 3; ++k) {
      std::vector<double> a(n, 0.0);
      a[3 + k] = 1.0;
      rows.push_back(a);
    }
    for (const auto& a : rows) addRow(a);
    std::vector<double> dep1(n), dep2(n);
    for (int j = 0; j < n; ++j) {
      dep1[j] = rows[0][j] - 2.0 * rows[3][j];
      dep2[j] = 0.5 * rows[6][j] + rows[7][j] - rows[1][j];
    }
    addRow(dep1);
    addRow(dep2);
    ok &= save(dir, qp, "s3_dependent_equalities", "optimal");
  }
  // Infeasible: four feet, f_z <= 30 N and |qdd| <= 0.1: gravity cannot be balanced (eq. 4).
  {
    io::DenseQp qp = stand[150];
    for (int j = 0; j < 18; ++j) {
      qp.lb[j] = -0.1;
      qp.ub[j] = 0.1;
    }
    for (int leg = 0; leg < 4; ++leg) qp.ub[18 + 3 * leg + 2] = 30.0;
    ok &= save(dir, qp, "s1_infeasible_weak_feet", "infeasible");
  }
  // Invalid: a NaN in the linear term (a broken task reference).
  {
    io::DenseQp qp = trot[100];
    qp.f[4] = std::numeric_limits<double>::quiet_NaN();
    ok &= save(dir, qp, "s1_invalid_nan", "invalid_input");
  }
  return ok ? 0 : 1;
}
