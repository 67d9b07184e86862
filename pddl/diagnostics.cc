#include "pddl/diagnostics.h"

namespace betty::pddl {

std::string format_position(std::string_view file, SourceLocation loc) {
  std::string out(file);
  if (loc.line != 0) {
    out += ':' + std::to_string(loc.line) + ':' + std::to_string(loc.column);
  }
  out += ": ";
  return out;
}

static std::string compose(const std::string& file, SourceLocation loc, const std::string& msg) {
  return format_position(file, loc) + "error: " + msg;
}

InputError::InputError(std::string file, SourceLocation loc, std::string message,
                       ErrorCategory category)
    : std::runtime_error(compose(file, loc, message)),
      file_(std::move(file)),
      loc_(loc),
      message_(std::move(message)),
      category_(category) {}

std::string Warning::to_string() const {
  return format_position(file, loc) + "warning: " + message;
}

std::string quote(std::string_view name) {
  constexpr size_t kMax = 64;
  if (name.size() <= kMax) return "'" + std::string(name) + "'";
  return "'" + std::string(name.substr(0, kMax)) + "...' (" + std::to_string(name.size()) +
         " characters)";
}

}  // namespace betty::pddl
