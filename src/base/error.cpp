#include "kinema/base/error.h"

namespace kinema {

void fail_at(const std::string& path, int line, const std::string& message,
             const std::string& subject) {
  if (line > 0) throw InputError(path + ":" + std::to_string(line) + ": " + message, subject);
  throw InputError(path + ": " + message, subject);
}

}  // namespace kinema
