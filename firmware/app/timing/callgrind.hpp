// firmware/app/timing — collect callgrind counts around one region (issue 7), shared by
// wbc-timing (--replay-tick --callgrind) and wbc-qp-sequence (--callgrind-tick).
//
// Room: host/dev tools only. valgrind/callgrind.h is used when found (host: package
// valgrind); without it the calls do nothing. Run the tool under valgrind
// --tool=callgrind --instr-atstart=no --collect-atstart=no so only the region counts.
#pragma once

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define WBC_HAVE_CALLGRIND 1
#endif
#endif
#ifndef WBC_HAVE_CALLGRIND
#define WBC_HAVE_CALLGRIND 0
#endif

namespace wbc::timing {

/// Start collecting (instrumentation on, collection toggled on).
inline void callgrindBegin() {
#if WBC_HAVE_CALLGRIND
  CALLGRIND_START_INSTRUMENTATION;
  CALLGRIND_TOGGLE_COLLECT;
#endif
}

/// Stop collecting (collection toggled off, instrumentation off).
inline void callgrindEnd() {
#if WBC_HAVE_CALLGRIND
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_STOP_INSTRUMENTATION;
#endif
}

}  // namespace wbc::timing
