#include "kinema/error.h"

namespace kinema {

void fail_at(const std::string& path, int line, const std::string& message) {
  if (line > 0) throw InputError(path + ":" + std::to_string(line) + ": " + message);
  throw InputError(path + ": " + message);
}

}  // namespace kinema
