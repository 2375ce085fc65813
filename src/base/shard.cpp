#include "kinema/base/shard.h"

#include <cstdlib>
#include <limits>

#include "kinema/base/error.h"
#include "kinema/base/text.h"

namespace kinema {
namespace {

// Decimal digits only, within int: parse_number alone would take a sign.
std::optional<int> parse_digits(std::string_view text) {
  int value = 0;
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos ||
      !parse_number(text, value)) {
    return std::nullopt;
  }
  return value;
}

const std::string int_max = std::to_string(std::numeric_limits<int>::max());

// A variable that must hold a whole number of zero or more.
int integer_variable(const Environment& environment, const std::string& name) {
  const std::string value = environment(name).value_or("");
  const std::optional<int> number = parse_digits(value);
  if (!number) {
    throw InputError(name + "=" + quote(value) + ": expected a whole number from 0 to " + int_max);
  }
  return *number;
}

Shard slurm_shard(const Environment& environment, std::optional<int> count) {
  const auto has = [&](const char* name) { return environment(name).has_value(); };
  if (!has("SLURM_ARRAY_TASK_COUNT")) {
    throw InputError(
        "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not (Slurm sets both in a "
        "job array)");
  }
  const long long id = integer_variable(environment, "SLURM_ARRAY_TASK_ID");
  const long long tasks = integer_variable(environment, "SLURM_ARRAY_TASK_COUNT");
  const long long min =
      has("SLURM_ARRAY_TASK_MIN") ? integer_variable(environment, "SLURM_ARRAY_TASK_MIN") : 0;
  const long long step =
      has("SLURM_ARRAY_TASK_STEP") ? integer_variable(environment, "SLURM_ARRAY_TASK_STEP") : 1;
  const std::string where = "Slurm array task " + std::to_string(id);
  if (tasks < 1) throw InputError(where + ": SLURM_ARRAY_TASK_COUNT must be at least 1");
  if (step < 1) throw InputError(where + ": SLURM_ARRAY_TASK_STEP must be at least 1");
  // A list such as --array=1,2,7 is not evenly spaced: task ID minus the minimum, divided
  // by the step, would not number the tasks 0 to COUNT-1.
  const bool even =
      !has("SLURM_ARRAY_TASK_MAX") ||
      integer_variable(environment, "SLURM_ARRAY_TASK_MAX") == min + (tasks - 1) * step;
  const long long offset = id - min;
  if (!even || offset < 0 || offset % step != 0 || offset / step >= tasks) {
    throw InputError(where + ": the array's " + std::to_string(tasks) +
                     " task IDs are not evenly spaced from " + std::to_string(min) +
                     " (submit it as --array=0-" + std::to_string(tasks - 1) + ")");
  }
  if (count && *count != tasks) {
    throw InputError(where + ": the shard count " + std::to_string(*count) +
                     " differs from the array's " + std::to_string(tasks) + " tasks");
  }
  return {int(offset / step), int(tasks)};
}

}  // namespace

Shard parse_shard(std::string_view text) {
  const std::string quoted = "shard " + quote(text);
  const std::size_t slash = text.find('/');
  const std::optional<int> index =
      slash == std::string_view::npos ? std::nullopt : parse_digits(text.substr(0, slash));
  const std::optional<int> count =
      slash == std::string_view::npos ? std::nullopt : parse_digits(text.substr(slash + 1));
  if (!index || !count) {
    throw InputError(quoted + ": expected I/N, shard I (from 0) of N, with whole numbers up to " +
                     int_max);
  }
  if (*count < 1) throw InputError(quoted + ": the shard count must be at least 1");
  if (*index >= *count) {
    throw InputError(quoted + ": the shard index must be from 0 to " + std::to_string(*count - 1));
  }
  return {*index, *count};
}

int parse_shard_count(std::string_view text) {
  const std::optional<int> count = parse_digits(text);
  if (!count || *count < 1) {
    throw InputError("shard count " + quote(text) + ": expected a whole number from 1 to " +
                     int_max);
  }
  return *count;
}

std::optional<std::string> process_environment(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (!value || !*value) return std::nullopt;
  return std::string(value);
}

Shard shard_from_environment(const Environment& environment, std::optional<int> count) {
  // Empty values count as unset, whatever `environment` returns.
  const Environment set = [&](const std::string& name) -> std::optional<std::string> {
    auto value = environment(name);
    if (value && value->empty()) return std::nullopt;
    return value;
  };
  if (set("SLURM_ARRAY_TASK_ID")) return slurm_shard(set, count);
  if (set("JOB_COMPLETION_INDEX")) {
    const int index = integer_variable(set, "JOB_COMPLETION_INDEX");
    if (!count) {
      throw InputError(
          "JOB_COMPLETION_INDEX is set but the shard count is not given (the Job's "
          "completions)");
    }
    if (index < 0 || index >= *count) {
      throw InputError("JOB_COMPLETION_INDEX=" + std::to_string(index) + ": must be from 0 to " +
                       std::to_string(*count - 1) + " for " + std::to_string(*count) + " shards");
    }
    return {index, *count};
  }
  throw InputError(
      "no scheduler's shard in the environment: neither SLURM_ARRAY_TASK_ID (a Slurm job "
      "array) nor JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set");
}

ShardBlock shard_block(const Shard& shard, int total) {
  const auto at = [&](long long i) { return int(i * total / shard.count); };
  return {at(shard.index), at(shard.index + 1LL)};
}

}  // namespace kinema
