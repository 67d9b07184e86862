// The time and memory limits of `betty plan` (docs/cli.md, "Limits"), enforced for the whole
// process, wherever the time or memory goes: parsing, grounding, heuristics, search, plugin calls,
// validation.
//
//   limits::Watchdog::start(deadline);        // a thread that ends the process at the deadline
//   limits::set_memory_ceiling(512 << 20);    // allocations beyond the limit fail (bad_alloc)
//   limits::Watchdog::phase("grounding");     // named in the message if time runs out
//   ...
//   limits::Watchdog::disarm();               // before the plan file is renamed into place
//
// Time: the search checks the clock itself and stops with its statistics; everything else (a long
// grounding, a plugin call that never returns) is ended by the watchdog: shortly after the deadline
// it prints "out of time" and ends the process with _exit(23), without running destructors or
// atexit handlers. It removes the temporary plan file first, so a plan file is either complete or
// absent. Once disarmed it never fires.
//
// Memory: the address space is capped (RLIMIT_AS) at the limit plus what the program has mapped
// but not in memory when the cap is set (unread pages of the executable and its libraries, thread
// stacks not yet used: the allowance, a few MiB), so that resident memory stays at or below the
// limit plus the allowance; allocations beyond it throw std::bad_alloc, which every command turns
// into exit 22.
#pragma once

#include <chrono>
#include <cstddef>

namespace betty::limits {

class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;
  // Starts the watchdog thread (once per process); it fires `grace` after `deadline`, which lets
  // the search's own limit check report first.
  static void start(Clock::time_point deadline,
                    Clock::duration grace = std::chrono::milliseconds(100));
  // What the run is doing now (a string literal), for the message: "grounding", "search", ...
  static void phase(const char* what);
  // A file to remove if time runs out (the temporary plan file), or nullptr. The path is copied.
  static void temporary_file(const char* path);
  // From now on the watchdog never fires. If it has fired already, this never returns (the
  // process is ending with exit code 23).
  static void disarm();
};

// Caps the address space at `limit_bytes` plus the allowance (see above). Returns the allowance
// in bytes, or 0 when no cap was set (under AddressSanitizer, which reserves terabytes of
// shadow memory).
size_t set_memory_ceiling(size_t limit_bytes);

}  // namespace betty::limits
