// The spreading case from the command line: the preset, then --gap and --base, then each
// --set in order; the same options written back as shell words for stored command lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "apps/case_options.hpp"
#include "sim/schema/errors.hpp"

namespace test_case_options {

using jam::app::apply_case_setting;
using jam::app::spreading_case_from;

std::string refusal(const std::string& assignment) {
  jam::SpreadingCase c = jam::spreading_preset("quick");
  try {
    apply_case_setting(c, assignment);
  } catch (const jam::ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(CaseOptions, PresetThenNamedOptionsThenSetsInOrder) {
  const jam::SpreadingCase preset = jam::spreading_preset("quick");
  const jam::SpreadingCase c =
      spreading_case_from("quick", 3.5e-4, "smooth", {"blade_speed=0.05", "seed=7", "blade_speed=0.06"});
  EXPECT_DOUBLE_EQ(c.gap_height, 3.5e-4);
  EXPECT_EQ(c.base, jam::BaseType::smooth);
  EXPECT_DOUBLE_EQ(c.blade_speed, 0.06);  // the last --set wins
  EXPECT_EQ(c.seed, 7u);
  // Zero gap and an empty base keep the preset's.
  const jam::SpreadingCase same = spreading_case_from("quick", 0.0, "", {});
  EXPECT_DOUBLE_EQ(same.gap_height, preset.gap_height);
  EXPECT_EQ(same.base, preset.base);
}

TEST(CaseOptions, TheContactModelKeysReachTheCase) {
  const jam::SpreadingCase c = spreading_case_from(
      "quick", 0.0, "", {"adhesion_convention=edem", "rolling_limit=net", "rolling_stiffness_factor=2.5"});
  EXPECT_EQ(c.contact.adhesion_convention, jam::AdhesionConvention::edem);
  EXPECT_EQ(c.contact.rolling_limit, jam::RollingLimit::net);
  EXPECT_DOUBLE_EQ(c.contact.rolling_stiffness_factor, 2.5);
}

TEST(CaseOptions, EveryListedKeyIsKnownAndChecksItsValue) {
  const std::vector<std::string> keys = jam::app::case_setting_keys();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "blade_speed"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "adhesion_convention"), keys.end());
  // No key takes a bare word it cannot mean; each refusal names the key, not an unknown one.
  for (const std::string& k : keys) {
    const std::string r = refusal(k + "=x");
    EXPECT_TRUE(has(r, k)) << r;
    EXPECT_FALSE(has(r, "unknown")) << r;
  }
}

TEST(CaseOptions, MistakesNameTheKeyAndWhatWasExpected) {
  EXPECT_TRUE(has(refusal("blade_sped=0.05"), "blade_sped")) << refusal("blade_sped=0.05");
  EXPECT_TRUE(has(refusal("blade_speed=fast"), "blade_speed")) << refusal("blade_speed=fast");
  EXPECT_TRUE(has(refusal("blade_speed"), "key=value")) << refusal("blade_speed");
  EXPECT_TRUE(has(refusal("rolling_limit=sideways"), "rolling_limit")) << refusal("rolling_limit=sideways");
}

TEST(CaseOptions, ShellWordsGiveTheSameCaseBack) {
  const std::string words =
      jam::app::case_option_words("quick", 4.179e-4, "rough", {"title=two words", "blade_speed=0.05"});
  EXPECT_EQ(words, "--preset quick --gap 0.0004179 --base rough --set 'title=two words' --set blade_speed=0.05");
}

}  // namespace test_case_options
