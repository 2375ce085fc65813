// Splitting one run's frames into shards, so that many processes (a Slurm job array, a
// Kubernetes Indexed Job, GNU parallel) render one clip together and, between them, write
// exactly the files a single run writes.
//
// Shard I of N (0-based) gets the contiguous block [I*T/N, (I+1)*T/N) of the run's T items,
// with the products taken in 64 bits. The blocks tile 0..T-1 in order, their sizes differ by
// at most one, and when N > T some blocks are empty. Contiguous rather than every N-th item,
// so that a shard's frames are consecutive: its files sort together, and a re-queued shard
// resumes where it stopped.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace kinema {

struct Shard {
  int index = 0;  // 0 to count - 1
  int count = 1;  // at least 1
  bool operator==(const Shard&) const = default;
};

// "I/N": shard I (0-based) of N, both decimal digits only (no sign, no spaces), I < N.
// InputError naming the text otherwise, including numbers beyond int.
Shard parse_shard(std::string_view text);

// A shard count: decimal digits, 1 to INT_MAX. InputError otherwise.
int parse_shard_count(std::string_view text);

// Reads one environment variable: its value, or nullopt when unset. An empty value counts
// as unset (a scheduler that sets a variable sets it to a number).
using Environment = std::function<std::optional<std::string>(const std::string& name)>;

// This process's environment (getenv).
std::optional<std::string> process_environment(const std::string& name);

// The shard a scheduler assigned to this process, from `environment`:
//   - a Slurm job array: SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT, with
//     SLURM_ARRAY_TASK_MIN (default 0) and SLURM_ARRAY_TASK_STEP (default 1), so that
//     --array=1-8 or --array=0-20:4 number their tasks 0 to COUNT-1 too; an array that is not
//     evenly spaced (--array=1,2,7, checked against SLURM_ARRAY_TASK_MAX) is an error, since
//     its task IDs cannot say which block is whose;
//   - a Kubernetes Indexed Job: JOB_COMPLETION_INDEX, with the count from `count` (the Job's
//     completions; Kubernetes puts no count in the environment).
// Slurm's variables win when both are set. `count`, when given with Slurm, must agree with
// SLURM_ARRAY_TASK_COUNT. InputError when neither is set or a value is not a number in range.
Shard shard_from_environment(const Environment& environment, std::optional<int> count);

// The items [begin, end) that `shard` gets of `total` (the block in the comment at the top).
struct ShardBlock {
  int begin = 0;
  int end = 0;
  int size() const { return end - begin; }
  bool operator==(const ShardBlock&) const = default;
};
ShardBlock shard_block(const Shard& shard, int total);

}  // namespace kinema
