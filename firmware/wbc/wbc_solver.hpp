// firmware/wbc — stacks S1 (eq. 15: one weighted QP) and S3 (eq. 14: a cascade
// of QPs, eq. 13) over the tasks of tasks.hpp, solved with the project's own
// active-set solver (firmware/qp).
//
// Room: firmware core (tick path). The solver problems and workspaces are plain
// members (fixed-size, caller-owned in DAQP style); each level keeps its own
// workspace so the previous tick's active set warm-starts every solve.
#pragma once

#include <cstdint>

#include "controller/params.hpp"
#include "qp/qp_shapes.hpp"
#include "wbc/base_elimination.hpp"
#include "wbc/tasks.hpp"

namespace wbc {

/// Outcome of one stack solve.
enum class WbcStatus : std::uint8_t {
  kOk = 0,        ///< every level optimal
  kFallback = 1,  ///< S3: a lower level failed; the solution of the level above is used (flagged)
  kFailed = 2,    ///< no usable solution (S1 failed, or S3's first level failed)
  kPartial = 3,   ///< the QP step budget (ControllerParams::qp_step_budget) was reached: x is
                  ///< the GI iterate (eq. 4 met, inequality rows violated by
                  ///< WbcSolveInfo::viol_*; the controller holds its last optimal solution
                  ///< instead); the next tick's hot start continues from the working set
};

/// Name for logs ("ok", "fallback", "failed", "partial").
constexpr const char* wbcStatusName(WbcStatus s) {
  switch (s) {
    case WbcStatus::kOk:
      return "ok";
    case WbcStatus::kFallback:
      return "fallback";
    case WbcStatus::kFailed:
      return "failed";
    case WbcStatus::kPartial:
      return "partial";
  }
  return "unknown";
}

struct WbcSolveInfo {
  WbcStatus status = WbcStatus::kFailed;
  qp::Status qp_status[3] = {qp::Status::kInvalidInput, qp::Status::kInvalidInput,
                             qp::Status::kInvalidInput};  ///< per level (S1: level 0)
  int iterations[3] = {0, 0, 0};                          ///< per level
  int levels = 0;                                         ///< QPs solved this tick
  std::int64_t solve_ns[3] = {0, 0, 0};                   ///< wall time of each level's solve [ns]
  bool contact_exact = false;        ///< S3: contacts met exactly, the level-1 QP was not needed
  int eq_dropped[3] = {0, 0, 0};     ///< dependent priority rows removed per level (S3)
  Scalar primal_residual = 0;        ///< worst relative constraint violation over levels
  Scalar objective = 0;              ///< of the last level solved
  bool torque_rows = false;          ///< the torque rows (addition to eq. 4/10-12) were in the QP
  bool torque_rows_dropped = false;  ///< ... made it infeasible: solved again without them
  /// Largest violation by the returned x (non-zero only in a kPartial tick: the GI iterate,
  /// which the controller does not apply): friction pyramid rows (eq. 10) [N], torque rows [N m],
  /// acceleration bounds (eq. 11) [m/s^2 or rad/s^2], force bounds (eq. 12) [N].
  Scalar viol_friction = 0;
  Scalar viol_torque = 0;
  Scalar viol_qdd_bound = 0;
  Scalar viol_force_bound = 0;
};

class WbcStack {
 public:
  /// Forget the warm starts (after a mode change).
  void reset();
  /// Stack S1 (eq. 15): min sum_k w_k ||A_k x - b_k||^2 + lambda ||x||^2 s.t. eq. 4, 10-12
  /// and the torque rows when built (tasks.hpp; solved again without them if infeasible).
  /// Solved with eq. 4 eliminated (base_elimination.hpp): the same optimum, no equality rows.
  void solveS1(const WbcTasks& t, const ControllerParams& p, VecX& x, WbcSolveInfo& info);
  /// Stack S3 (eq. 13-14): contact, then orientation, then posture as strict levels. Each
  /// level keeps the optima of the levels above as equalities A_j x = A_j x_j*; rows that
  /// are linearly dependent on the ones already there (two feet on one rigid trunk, the
  /// orientation rows against the contact rows) are detected and dropped by the solver's
  /// dependency test on the active equality set, never by guessing their rank here.
  void solveS3(const WbcTasks& t, const ControllerParams& p, VecX& x, WbcSolveInfo& info);

  /// Solution of S3 level `k` (0 contact, 1 orientation, 2 posture) of the last solveS3()
  /// (for tests and telemetry).
  const Eigen::Matrix<qp::Real, kNx, 1>& s3LevelSolution(int k) const { return s3_res_[k].x; }
  /// The last S1 problem in the paper's variables x = [qdd; F] with eq. 4 as equality rows
  /// (for recording instances, wbc-qp replays them).
  const qp::S1Problem& s1Problem() const { return s1_; }
  /// The last S1 problem as solved: eq. 4 eliminated (base_elimination.hpp).
  const qp::S1rProblem& s1SolvedProblem() const { return s1r_; }
  /// The last S3 problem as solved at its final level (constraints incl. priority rows).
  const qp::S3Problem& s3Problem() const { return s3_; }

 private:
  /// S3 cascade of solveS3() with or without the torque rows.
  void solveS3Levels(const WbcTasks& t, const ControllerParams& p, bool with_torque, VecX& x,
                     WbcSolveInfo& info);
  qp::Settings settings_{};
  qp::S1Problem s1_{};  ///< S1 in x, built every tick, then reduced into s1r_
  BaseElimination elim_{};
  qp::S1rProblem s1r_{};
  qp::S1rWorkspace s1r_ws_{};
  qp::S1rResult s1r_res_{};
  qp::S3Problem s3_{};
  qp::S3Workspace s3_ws_[3]{};
  qp::S3Result s3_res_[3]{};
};

}  // namespace wbc
