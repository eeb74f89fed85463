// codegen — emits the fixed-size C++ model of one quadruped.
#pragma once

#include <string>

#include "quadruped_model.hpp"

namespace wbc::codegen {

struct GeneratedFiles {
  std::string header;  ///< wbc_model_<name>.hpp
  std::string source;  ///< wbc_model_<name>.cpp
};

/// Generates the model code. Deterministic: the same model and name give the
/// same bytes. Throws ModelError if the model fails the generator's own
/// numeric self-check (M positive definite at the zero posture).
GeneratedFiles generateModel(const QuadrupedModel& model, const std::string& name);

/// Human-readable summary (links, joints, masses, limits, feet at zero angles).
std::string summarize(const QuadrupedModel& model, const std::string& name);

}  // namespace wbc::codegen
