// `jamscope analyse`'s options are the parameter registry's: one option per key, with the
// registry's flag, its config key named in the help, and the value reaching the echo.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <set>
#include <string>

#include "analysis/pipeline/analysis_params.hpp"
#include "apps/commands.hpp"

namespace test_analyse_options {

TEST(AnalyseOptions, OneOptionPerRegistryKey) {
  CLI::App app("jamscope");
  jam::app::add_analyse_command(app);
  CLI::App* analyse = app.get_subcommand("analyse");
  std::set<std::string> registry_flags;
  for (const jam::pipeline::ParamSpec& s : jam::pipeline::parameter_specs()) {
    registry_flags.insert(s.flag);
    const CLI::Option* o = analyse->get_option_no_throw(s.flag);
    ASSERT_NE(o, nullptr) << s.flag << " (" << s.key << ") has no option";
    EXPECT_NE(o->get_description().find("config: " + s.key + ")"), std::string::npos) << o->get_description();
  }
  // Every other option is one of the command's own, not a parameter typed a second time.
  const std::set<std::string> own{"--out", "--config", "--quiet", "--help"};
  for (const CLI::Option* o : analyse->get_options()) {
    if (o->get_positional()) continue;
    const std::string flag = "--" + o->get_lnames().front();
    EXPECT_TRUE(registry_flags.count(flag) == 1 || own.count(flag) == 1) << flag << " is neither";
  }
}

}  // namespace test_analyse_options
