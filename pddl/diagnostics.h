// Diagnostics of the PDDL front end: source locations, input errors and warnings.
//
// Every error that input can cause is an `InputError`. It carries the file, the line and column
// (1-based) and a category that decides the process exit code (see `tools/exit_codes.h`):
//
//   ErrorCategory::kInput        malformed or inconsistent input (exit 31)
//   ErrorCategory::kUnsupported  valid PDDL outside the supported fragment (exit 34)
//
// `InputError::what()` is the complete message in the usual compiler form:
//   domain.pddl:12:7: error: unknown predicate 'on-table'
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace betty::pddl {

struct SourceLocation {
  uint32_t line = 0;    // 1-based; 0 means "no position" (e.g. a whole file)
  uint32_t column = 0;  // 1-based
};

enum class ErrorCategory { kInput, kUnsupported };

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, SourceLocation loc, std::string message,
             ErrorCategory category = ErrorCategory::kInput);

  const std::string& file() const { return file_; }
  SourceLocation location() const { return loc_; }
  const std::string& message() const { return message_; }
  ErrorCategory category() const { return category_; }

 private:
  std::string file_;
  SourceLocation loc_;
  std::string message_;
  ErrorCategory category_;
};

struct Warning {
  std::string file;
  SourceLocation loc;
  std::string message;
  std::string to_string() const;
};

// Formats "file:line:column: " (or "file: " without a position).
std::string format_position(std::string_view file, SourceLocation loc);

// Quotes a name for a message, shortening absurdly long ones so that a message stays readable.
std::string quote(std::string_view name);

}  // namespace betty::pddl
