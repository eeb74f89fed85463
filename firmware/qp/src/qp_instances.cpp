// Explicit instantiations of the shapes the controller uses, compiled with the firmware
// flags so that -fno-exceptions / -Werror problems show up in the embedded build.
#include "qp/qp_shapes.hpp"
#include "qp/qp_solver.hpp"

namespace wbc::qp {

template Status solve<kS1Vars, kS1MaxEq, kS1MaxIneq>(const S1Problem&, const Settings&,
                                                     S1Workspace&, S1Result&);
template Status solve<kS1rVars, 0, kS1rMaxIneq>(const S1rProblem&, const Settings&, S1rWorkspace&,
                                                S1rResult&);
template Status solve<kS1Vars, kS3MaxEq, kS1MaxIneq>(const S3Problem&, const Settings&,
                                                     S3Workspace&, S3Result&);

}  // namespace wbc::qp
