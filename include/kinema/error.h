// Errors that reach the user: one line, `path:line: what is wrong`.
#pragma once

#include <stdexcept>
#include <string>

namespace kinema {

// Bad input (a malformed file, an impossible option). The CLI prints what() on one line
// and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "path:line: message", or "path: message" when line is 0.
[[noreturn]] void fail_at(const std::string& path, int line, const std::string& message);

}  // namespace kinema
