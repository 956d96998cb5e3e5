// The analyse parameters' one registry (analysis/pipeline/analysis_params.hpp): the echo,
// the config reader and the command line's options are generated from it, so these tests
// fail when any of them drifts from the others.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "analysis/pipeline/analysis_params.hpp"
#include "sim/schema/errors.hpp"

namespace test_analysis_params {

using nlohmann::json;
using jam::pipeline::AnalysisParams;
using jam::pipeline::ParamKind;
using jam::pipeline::ParamSpec;
using jam::pipeline::parameter_specs;

// Every leaf of j as a dotted key.
void leaves(const json& j, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) {
      leaves(v, key, out);
    } else {
      out.insert(key);
    }
  }
}

TEST(AnalysisParamsRegistry, TheEchoHasExactlyTheRegistryKeysWithTheirDefaults) {
  const json echo = jam::pipeline::parameters_json(AnalysisParams{});
  std::set<std::string> echoed;
  leaves(echo, "", echoed);
  std::set<std::string> registered;
  for (const ParamSpec& s : parameter_specs()) {
    EXPECT_TRUE(registered.insert(s.key).second) << "key twice: " << s.key;
    const json* v = jam::pipeline::find_path(echo, s.key);
    ASSERT_NE(v, nullptr) << s.key;
    EXPECT_EQ(*v, s.default_value) << s.key;
    // A value the data decide has a rule that says how; a fixed one has none.
    EXPECT_EQ(s.default_value.is_null(), s.optional) << s.key;
    if (s.optional) {
      EXPECT_FALSE(s.derived.empty()) << s.key << " says nothing of its data-derived default";
    }
  }
  EXPECT_EQ(echoed, registered);
}

TEST(AnalysisParamsRegistry, FlagsAreUniqueOptionsWithHelp) {
  std::set<std::string> flags;
  for (const ParamSpec& s : parameter_specs()) {
    EXPECT_EQ(s.flag.rfind("--", 0), 0u) << s.flag;
    EXPECT_TRUE(flags.insert(s.flag).second) << "flag twice: " << s.flag;
    EXPECT_GT(s.help.size(), 10u) << s.flag;
    EXPECT_EQ(s.kind == ParamKind::choice, !s.choices.empty()) << s.key;
  }
}

// Each key set through the registry's own text conversion (what the command line does)
// changes exactly that key in the echo, and the echo reads back to the same parameters.
TEST(AnalysisParamsRegistry, EveryKeyIsSetFromTextAndEchoedBack) {
  for (const ParamSpec& s : parameter_specs()) {
    std::vector<std::string> words;
    switch (s.kind) {
      case ParamKind::choice: words = s.choices; break;
      case ParamKind::boolean: words = {"true", "false"}; break;
      // Values every rule accepts: in (0, 1] for the fractions, < 0 for the wall ids.
      case ParamKind::integer: words = {s.key == "clusters.base_id" ? "-7" : s.key == "clusters.blade_id" ? "-9" : "1"}; break;
      case ParamKind::number: words = {"0.5"}; break;
    }
    for (const std::string& w : words) {
      AnalysisParams p;
      json cli = json::object();
      jam::pipeline::at_path(cli, s.key) = jam::pipeline::parameter_value(s, w);
      jam::pipeline::apply_parameters(p, cli, "command line");
      const json echo = jam::pipeline::parameters_json(p);
      EXPECT_EQ(*jam::pipeline::find_path(echo, s.key), *jam::pipeline::find_path(cli, s.key)) << s.key << " = " << w;
      AnalysisParams back;
      jam::pipeline::apply_parameters(back, echo, "echo");
      EXPECT_EQ(jam::pipeline::parameters_json(back), echo) << s.key;
    }
  }
}

TEST(AnalysisParamsRegistry, TextOfTheWrongKindIsRefusedWithWhatWasExpected) {
  const auto& specs = parameter_specs();
  auto spec = [&](const std::string& key) -> const ParamSpec& {
    for (const ParamSpec& s : specs)
      if (s.key == key) return s;
    throw std::logic_error("no spec " + key);
  };
  auto refusal = [](const ParamSpec& s, const std::string& text) -> std::string {
    try {
      jam::pipeline::parameter_value(s, text);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(refusal(spec("events.baseline_span"), "0.1s"), "expected a number, got '0.1s'");
  EXPECT_EQ(refusal(spec("clusters.min_persistent_frames"), "2.5"), "expected an integer, got '2.5'");
  EXPECT_EQ(refusal(spec("events.refine_baseline"), "maybe"), "expected true or false, got 'maybe'");
  EXPECT_EQ(jam::pipeline::parameter_value(spec("events.baseline_span"), "2e-3"), json(2e-3));
  // A choice's word goes to apply_parameters, which names the accepted ones.
  AnalysisParams p;
  json cli = {{"signal", jam::pipeline::parameter_value(spec("signal"), "base_force_y")}};
  try {
    jam::pipeline::apply_parameters(p, cli, "command line");
    ADD_FAILURE() << "accepted base_force_y";
  } catch (const jam::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("signal: expected \"base_force_z\" or \"blade_force_x\""), std::string::npos)
        << e.what();
  }
}

}  // namespace test_analysis_params
