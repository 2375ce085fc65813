// Shards: parsing I/N, the scheduler's environment, and the split of a run's frames.
#include "kinema/base/shard.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "kinema/base/error.h"

namespace kinema {
namespace {

// What shard_from_environment sees: only these variables are set.
Environment fake(std::map<std::string, std::string> variables) {
  return [variables = std::move(variables)](const std::string& name) -> std::optional<std::string> {
    const auto it = variables.find(name);
    if (it == variables.end()) return std::nullopt;
    return it->second;
  };
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Shard, ParsesIndexOfCount) {
  EXPECT_EQ(parse_shard("0/1"), (Shard{0, 1}));
  EXPECT_EQ(parse_shard("2/3"), (Shard{2, 3}));
  EXPECT_EQ(parse_shard("2147483646/2147483647"), (Shard{2147483646, 2147483647}));
  EXPECT_EQ(parse_shard("007/10"), (Shard{7, 10}));
}

TEST(Shard, RejectsEverythingElseNamingTheText) {
  for (const char* text :
       {"3/3",           "-1/2", "1/0",  "0/0",   "x/2",   "1/x",   "99999999999/2",
        "1/99999999999", "1",    "/2",   "1/",    "",      "1/2/3", " 1/2",
        "1/2 ",          "+1/2", "1/-2", "0x1/2", "1.0/2", "auto"}) {
    const std::string message = error_of([&] { parse_shard(text); });
    EXPECT_EQ(message.rfind("shard '" + std::string(text) + "': ", 0), 0u)
        << text << ": " << message;
  }
  EXPECT_NE(error_of([] { parse_shard("3/3"); }).find("from 0 to 2"), std::string::npos);
  EXPECT_NE(error_of([] { parse_shard("1/0"); }).find("at least 1"), std::string::npos);
  EXPECT_NE(error_of([] { parse_shard("99999999999/2"); }).find("2147483647"), std::string::npos);
}

TEST(Shard, ParsesCounts) {
  EXPECT_EQ(parse_shard_count("1"), 1);
  EXPECT_EQ(parse_shard_count("2147483647"), 2147483647);
  for (const char* text : {"0", "-1", "", "x", "2147483648", "99999999999", "1e3", " 3"}) {
    EXPECT_EQ(error_of([&] { parse_shard_count(text); }).rfind("shard count '", 0), 0u) << text;
  }
}

TEST(Shard, BlocksTileTheRunInOrderAndDifferByAtMostOne) {
  for (int total : {0, 1, 2, 5, 21, 517}) {
    for (int count : {1, 2, 3, 7, 600}) {
      int next = 0, smallest = total, largest = 0;
      for (int index = 0; index < count; ++index) {
        const ShardBlock block = shard_block({index, count}, total);
        ASSERT_EQ(block.begin, next) << index << "/" << count << " of " << total;
        ASSERT_GE(block.size(), 0);
        smallest = std::min(smallest, block.size());
        largest = std::max(largest, block.size());
        next = block.end;
      }
      EXPECT_EQ(next, total) << count << " shards of " << total;
      EXPECT_LE(largest - smallest, 1) << count << " shards of " << total;
    }
  }
  EXPECT_EQ(shard_block({0, 3}, 10), (ShardBlock{0, 3}));
  EXPECT_EQ(shard_block({1, 3}, 10), (ShardBlock{3, 6}));
  EXPECT_EQ(shard_block({2, 3}, 10), (ShardBlock{6, 10}));
  // More shards than frames: some are empty.
  EXPECT_EQ(shard_block({0, 5}, 2).size(), 0);
  EXPECT_EQ(shard_block({4, 5}, 2), (ShardBlock{1, 2}));
}

TEST(Shard, BlocksDoNotOverflowAtTheLimits) {
  const int max = 2147483647;
  EXPECT_EQ(shard_block({max - 1, max}, max), (ShardBlock{max - 1, max}));
  EXPECT_EQ(shard_block({1, 2}, max), (ShardBlock{max / 2, max}));
}

TEST(ShardFromEnvironment, SlurmArrayFromZero) {
  const auto env = [](const char* id) {
    return fake({{"SLURM_ARRAY_TASK_ID", id},
                 {"SLURM_ARRAY_TASK_COUNT", "3"},
                 {"SLURM_ARRAY_TASK_MIN", "0"},
                 {"SLURM_ARRAY_TASK_MAX", "2"},
                 {"SLURM_ARRAY_TASK_STEP", "1"}});
  };
  EXPECT_EQ(shard_from_environment(env("0"), std::nullopt), (Shard{0, 3}));
  EXPECT_EQ(shard_from_environment(env("2"), std::nullopt), (Shard{2, 3}));
  EXPECT_EQ(shard_from_environment(env("2"), 3), (Shard{2, 3}));
  EXPECT_NE(error_of([&] { shard_from_environment(env("2"), 4); }).find("differs"),
            std::string::npos);
}

TEST(ShardFromEnvironment, SlurmArrayFromOneOrWithAStepIsNumberedFromZero) {
  // --array=1-4
  EXPECT_EQ(shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", "1"},
                                         {"SLURM_ARRAY_TASK_COUNT", "4"},
                                         {"SLURM_ARRAY_TASK_MIN", "1"},
                                         {"SLURM_ARRAY_TASK_MAX", "4"}}),
                                   std::nullopt),
            (Shard{0, 4}));
  // --array=10-30:10
  EXPECT_EQ(shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", "30"},
                                         {"SLURM_ARRAY_TASK_COUNT", "3"},
                                         {"SLURM_ARRAY_TASK_MIN", "10"},
                                         {"SLURM_ARRAY_TASK_MAX", "30"},
                                         {"SLURM_ARRAY_TASK_STEP", "10"}}),
                                   std::nullopt),
            (Shard{2, 3}));
  // Without MIN (older Slurm, or set by hand): IDs from 0.
  EXPECT_EQ(
      shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}}),
                             std::nullopt),
      (Shard{1, 2}));
}

TEST(ShardFromEnvironment, SlurmArraysThatCannotBeNumberedAreErrors) {
  // --array=1,2,7: three tasks, but not evenly spaced.
  const std::string uneven = error_of([] {
    shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", "7"},
                                 {"SLURM_ARRAY_TASK_COUNT", "3"},
                                 {"SLURM_ARRAY_TASK_MIN", "1"},
                                 {"SLURM_ARRAY_TASK_MAX", "7"},
                                 {"SLURM_ARRAY_TASK_STEP", "1"}}),
                           std::nullopt);
  });
  EXPECT_NE(uneven.find("not evenly spaced"), std::string::npos) << uneven;
  EXPECT_NE(uneven.find("--array=0-2"), std::string::npos) << uneven;
  // An ID beyond the count.
  EXPECT_NE(error_of([] {
              shard_from_environment(
                  fake({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}),
                  std::nullopt);
            }).find("not evenly spaced"),
            std::string::npos);
  // No count, or values that are not numbers.
  EXPECT_NE(error_of([] {
              shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", "0"}}), std::nullopt);
            }).find("SLURM_ARRAY_TASK_COUNT is not"),
            std::string::npos);
  for (const char* id : {"x", "-1", "99999999999", "1.5"}) {
    const std::string message = error_of([&] {
      shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", id}, {"SLURM_ARRAY_TASK_COUNT", "3"}}),
                             std::nullopt);
    });
    EXPECT_EQ(message.rfind("SLURM_ARRAY_TASK_ID='" + std::string(id) + "': ", 0), 0u) << message;
  }
  EXPECT_NE(error_of([] {
              shard_from_environment(
                  fake({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "0"}}),
                  std::nullopt);
            }).find("at least 1"),
            std::string::npos);
}

TEST(ShardFromEnvironment, KubernetesIndexedJobTakesTheCountGiven) {
  const Environment env = fake({{"JOB_COMPLETION_INDEX", "4"}});
  EXPECT_EQ(shard_from_environment(env, 5), (Shard{4, 5}));
  EXPECT_NE(error_of([&] { shard_from_environment(env, 4); }).find("from 0 to 3"),
            std::string::npos);
  EXPECT_NE(error_of([&] { shard_from_environment(env, std::nullopt); }).find("shard count"),
            std::string::npos);
  EXPECT_EQ(error_of([] {
              shard_from_environment(fake({{"JOB_COMPLETION_INDEX", "x"}}), 2);
            }).rfind("JOB_COMPLETION_INDEX='x': ", 0),
            0u);
}

TEST(ShardFromEnvironment, SlurmWinsAndEmptyValuesAreUnset) {
  EXPECT_EQ(shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", "1"},
                                         {"SLURM_ARRAY_TASK_COUNT", "2"},
                                         {"JOB_COMPLETION_INDEX", "0"}}),
                                   std::nullopt),
            (Shard{1, 2}));
  EXPECT_EQ(
      shard_from_environment(fake({{"SLURM_ARRAY_TASK_ID", ""}, {"JOB_COMPLETION_INDEX", "1"}}), 2),
      (Shard{1, 2}));
}

TEST(ShardFromEnvironment, NothingSetIsAnErrorNamingBothVariables) {
  const std::string message = error_of([] { shard_from_environment(fake({}), 3); });
  EXPECT_NE(message.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << message;
  EXPECT_NE(message.find("JOB_COMPLETION_INDEX"), std::string::npos) << message;
}

TEST(ShardFromEnvironment, ProcessEnvironmentReadsGetenv) {
  setenv("KINEMA_SHARD_TEST_VARIABLE", "12", 1);
  EXPECT_EQ(process_environment("KINEMA_SHARD_TEST_VARIABLE"), "12");
  setenv("KINEMA_SHARD_TEST_VARIABLE", "", 1);
  EXPECT_EQ(process_environment("KINEMA_SHARD_TEST_VARIABLE"), std::nullopt);
  unsetenv("KINEMA_SHARD_TEST_VARIABLE");
  EXPECT_EQ(process_environment("KINEMA_SHARD_TEST_VARIABLE"), std::nullopt);
}

}  // namespace
}  // namespace kinema
