// Process exit codes of `betty`, the same as Fast Downward's where they apply, so that experiment
// tools read them unchanged. docs/exit-codes.md is the user-facing table; keep the two in step.
#pragma once

namespace betty::exit_code {

inline constexpr int kSuccess = 0;              // plan found / plan valid / command done
inline constexpr int kPlanInvalid = 1;          // `betty validate`: the plan is not valid
inline constexpr int kUnsolvable = 11;          // proved unsolvable
inline constexpr int kUnsolvedIncomplete = 12;  // search space exhausted by an incomplete search
inline constexpr int kOutOfMemory = 22;         // --memory-limit reached
inline constexpr int kOutOfTime = 23;           // --time-limit reached
inline constexpr int kCriticalError = 32;       // an internal error (a bug: please report it)
inline constexpr int kInputError = 31;          // malformed or inconsistent input files
inline constexpr int kPluginError = 33;         // a plugin failed to load or answer
inline constexpr int kUnsupported = 34;         // valid input outside the supported fragment
inline constexpr int kUsageError = 36;          // bad command line

}  // namespace betty::exit_code
