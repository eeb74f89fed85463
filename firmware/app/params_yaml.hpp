// firmware/app — loads robots/<name>/params.yaml into the fixed-size ControllerParams.
//
// Room: start-up code (host and robot computer), NOT reached by the tick: it
// may allocate and use yaml-cpp and std::string. Every key is required; a
// missing key, a wrong type, a NaN/inf, a negative gain or an out-of-range value
// is reported by name and nothing is returned.
#pragma once

#include <string>

#include "controller/params.hpp"

namespace wbc::app {

struct ParamsLoadResult {
  bool ok = false;
  std::string error;  ///< "<file>: <key>: <what is wrong>" when !ok
};

/// Parses `path` into `out` (only written when the whole file is valid).
ParamsLoadResult loadParams(const std::string& path, ControllerParams& out);

/// Same, from YAML text (for tests); `name` is used in messages.
ParamsLoadResult loadParamsFromString(const std::string& yaml, const std::string& name,
                                      ControllerParams& out);

}  // namespace wbc::app
