// What a program's exit status means, the same for ep, ep-hil and ep-firmware (the manual's
// table: docs/commands/ep.md, "Exit status"), so that scripts and CI can tell a run that failed
// its check from bad input or from a bug.
#pragma once

namespace ep::util {

inline constexpr int kExitDone = 0;         // done; a check that ran passed
inline constexpr int kExitFailed = 1;       // the run finished and its check failed (ep hil)
inline constexpr int kExitBadInput = 2;     // bad input or a missing device; nothing was done
inline constexpr int kExitStopped = 3;      // stopped before its end: a fault (ep-firmware),
                                            // a timeout before --count (ep telemetry)
inline constexpr int kExitInternalError = 70;   // a bug (sysexits' EX_SOFTWARE): please report it
inline constexpr int kExitInterrupted = 130;    // stopped by Ctrl-C: the same command continues

}  // namespace ep::util
