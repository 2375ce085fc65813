// Errors that reach the user: one line, `path:line: what is wrong`.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace kinema {

// Bad input (a malformed file, an impossible option). The CLI prints what() on one line
// and exits with status 2.
// `subject()` names the quantity it is about ("frames", "size", "fps_out"), when one option
// or argument fixes it, so that a caller can name its own flag or keyword without reading
// the message's words.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message, std::string subject = {})
      : std::runtime_error(message), subject_(std::move(subject)) {}
  const std::string& subject() const { return subject_; }

 private:
  std::string subject_;
};

// "path:line: message", or "path: message" when line is 0; `subject` as InputError's.
[[noreturn]] void fail_at(const std::string& path, int line, const std::string& message,
                          const std::string& subject = {});

}  // namespace kinema
