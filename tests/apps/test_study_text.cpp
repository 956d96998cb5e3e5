// The study file (`jamscope study --config`): what each key sets, and each mistake named by
// file and key before any case runs.
#include <gtest/gtest.h>

#include <string>

#include "apps/study_runner.hpp"
#include "sim/schema/errors.hpp"

namespace test_study_text {

using jam::app::parse_study_text;

std::string refusal(const std::string& text) {
  try {
    parse_study_text(text, "study.toml");
  } catch (const jam::ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(StudyText, EveryKeyReachesThePlan) {
  const jam::app::StudyPlan p = parse_study_text(R"(
preset = "quick"
gaps_d90 = [1.5, 2.0, 3]
bases = ["rough"]
seeds = [1, 2, 3]
jobs = 2
threads = 1
retries = 0
title = "gap sweep"
[set]
blade_speed = 0.05
seed_offset = 4
adhesion_convention = "edem"
)",
                                                 "study.toml");
  EXPECT_EQ(p.preset, "quick");
  EXPECT_TRUE(p.gaps.empty());
  ASSERT_EQ(p.gaps_d90.size(), 3u);
  EXPECT_DOUBLE_EQ(p.gaps_d90[2], 3.0);  // an integer in a float array is the number
  EXPECT_EQ(p.bases, (std::vector<std::string>{"rough"}));
  EXPECT_EQ(p.seeds, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(p.jobs, 2);
  EXPECT_EQ(p.threads, 1);
  EXPECT_EQ(p.retries, 0);
  EXPECT_EQ(p.title, "gap sweep");
  // [set] keeps its values' text exactly: the round-trip number, the integer, the word.
  EXPECT_EQ(p.sets, (std::vector<std::string>{"adhesion_convention=edem", "blade_speed=0.05", "seed_offset=4"}));
}

TEST(StudyText, DefaultsWhereTheFileIsSilent) {
  const jam::app::StudyPlan p = parse_study_text("gaps = [4e-4]\n", "study.toml");
  EXPECT_EQ(p.preset, "smoke");
  EXPECT_EQ(p.bases, (std::vector<std::string>{"rough", "smooth"}));
  EXPECT_EQ(p.seeds, (std::vector<std::int64_t>{1}));
  EXPECT_EQ(p.jobs, 1);
  EXPECT_EQ(p.retries, 1);
  ASSERT_EQ(p.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(p.gaps[0], 4e-4);
}

TEST(StudyText, MistakesNameTheFileAndTheKey) {
  EXPECT_TRUE(has(refusal("gapz = [1]\n"), "study.toml: gapz: unknown key")) << refusal("gapz = [1]\n");
  EXPECT_TRUE(has(refusal("jobs = 0\n"), "study.toml: jobs: expected an integer >= 1"));
  EXPECT_TRUE(has(refusal("jobs = \"2\"\n"), "study.toml: jobs: expected an integer >= 1"));
  EXPECT_TRUE(has(refusal("threads = 1.5\n"), "study.toml: threads: expected an integer >= 0"));
  EXPECT_TRUE(has(refusal("preset = 3\n"), "study.toml: preset: expected a string"));
  EXPECT_TRUE(has(refusal("set = 3\n"), "study.toml: set: expected a table"));
  EXPECT_TRUE(has(refusal("[set]\nblade_speed = [1, 2]\n"), "study.toml: set.blade_speed: expected a number or a string"));
  EXPECT_TRUE(has(refusal("gaps = [1e-4, \"wide\"]\n"), "study.toml: gaps"));
  // A TOML syntax error gives the line and column.
  EXPECT_TRUE(has(refusal("gaps = [1e-4\n"), "study.toml: line ")) << refusal("gaps = [1e-4\n");
}

}  // namespace test_study_text
