// Another study drawn beside a study's report (reference_study.hpp): its groups read from
// its study.json, kept through this study's study.json, matched by base and gap, and a bad
// file or group named with what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "analysis/report/reference_study.hpp"
#include "sim/schema/errors.hpp"

namespace test_reference_study {

namespace fs = std::filesystem;
using namespace jam::report;
using nlohmann::json;

fs::path study_with(const std::string& name, const json& j) {
  const fs::path d = fs::temp_directory_path() / ("jamscope_reference_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "study.json") << j.dump(2);
  return d;
}

json quick_groups() {
  return json::array({{{"base", "rough"}, {"gap_height", 3.134e-4}, {"gap_over_d90", 1.5}, {"cases", 3},
                       {"empty_area_fraction_mean", 0.633}, {"empty_area_fraction_sd", 0.025}, {"phi_mean", 3.9e-5}},
                      {{"base", "smooth"}, {"gap_height", 3.134e-4}, {"gap_over_d90", 1.5}, {"cases", 1},
                       {"empty_area_fraction_mean", 0.96}, {"empty_area_fraction_sd", nullptr}, {"phi_mean", nullptr}},
                      {{"base", "rough"}, {"gap_height", 4.179e-4}, {"gap_over_d90", nullptr}, {"cases", 0},
                       {"empty_area_fraction_mean", nullptr}}});
}

TEST(ReferenceStudy, ReadsTheGroupsAndKeepsThemThroughStudyJson) {
  const fs::path d = study_with("quick", {{"title", "quick preset, 3 seeds"}, {"groups", quick_groups()}});
  const ReferenceStudy r = read_reference_study(d);
  EXPECT_EQ(r.label, "quick preset, 3 seeds");
  EXPECT_EQ(r.source, d.string());
  ASSERT_EQ(r.groups.size(), 3u);
  EXPECT_EQ(r.groups[0].base, "rough");
  EXPECT_EQ(r.groups[0].cases, 3u);
  EXPECT_DOUBLE_EQ(r.groups[0].empty_mean, 0.633);
  ASSERT_TRUE(r.groups[0].empty_sd.has_value());
  EXPECT_DOUBLE_EQ(*r.groups[0].empty_sd, 0.025);
  EXPECT_FALSE(r.groups[1].empty_sd.has_value());  // one seed: no spread
  EXPECT_FALSE(r.groups[1].phi_mean.has_value());
  EXPECT_FALSE(r.groups[2].gap_over_d90.has_value());
  EXPECT_EQ(r.groups[2].cases, 0u);  // kept, not drawn

  const std::optional<ReferenceStudy> back = reference_from_json(json::parse(reference_json(r).dump()), "study.json");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->label, r.label);
  ASSERT_EQ(back->groups.size(), 3u);
  EXPECT_DOUBLE_EQ(back->groups[0].gap_height, 3.134e-4);
  EXPECT_DOUBLE_EQ(*back->groups[0].empty_sd, 0.025);
  EXPECT_FALSE(back->groups[1].empty_sd.has_value());
  EXPECT_TRUE(reference_json(std::nullopt).is_null());
  EXPECT_FALSE(reference_from_json(nullptr, "study.json").has_value());
}

TEST(ReferenceStudy, MatchesByGapOverD90ElseByTheGap) {
  const ReferenceStudy r = read_reference_study(study_with("match", {{"groups", quick_groups()}}));
  // Another heap (the paper preset's D90 differs a little): matched by gap / D90.
  const ReferenceGroup* g = reference_group_at(r, "rough", 3.2e-4, 1.51);
  ASSERT_NE(g, nullptr);
  EXPECT_DOUBLE_EQ(g->empty_mean, 0.633);
  EXPECT_EQ(reference_group_at(r, "rough", 3.134e-4, 1.6), nullptr);
  EXPECT_EQ(reference_group_at(r, "smooth", 4.179e-4, std::nullopt), nullptr);
  // Without gap / D90 on one side: the gap within 0.5 um.
  ASSERT_NE(reference_group_at(r, "rough", 4.1793e-4, std::nullopt), nullptr);
  EXPECT_EQ(reference_group_at(r, "rough", 4.19e-4, std::nullopt), nullptr);
}

TEST(ReferenceStudy, BadInputNamesTheFileAndTheKey) {
  const auto message = [](const fs::path& d) {
    try {
      read_reference_study(d);
    } catch (const jam::IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const fs::path none = fs::temp_directory_path() / "jamscope_reference_none";
  fs::remove_all(none);
  fs::create_directories(none);
  EXPECT_NE(message(none).find((none / "study.json").string() + ": no such file"), std::string::npos);
  const fs::path broken = study_with("broken", json::object());
  std::ofstream(broken / "study.json") << "{not json";
  EXPECT_NE(message(broken).find("study.json: not JSON"), std::string::npos);
  EXPECT_NE(message(study_with("nogroups", {{"cases", json::array()}})).find("no 'groups' array"), std::string::npos);
  json g = quick_groups();
  g[0].erase("gap_height");
  EXPECT_NE(message(study_with("nogap", {{"groups", g}})).find("a group lacks 'gap_height' (expected a number)"),
            std::string::npos);
  g = quick_groups();
  g[0].erase("empty_area_fraction_mean");
  EXPECT_NE(message(study_with("noempty", {{"groups", g}})).find("lacks 'empty_area_fraction_mean'"), std::string::npos);
  g = quick_groups();
  g[0]["gap_height"] = -1.0;
  EXPECT_NE(message(study_with("negative", {{"groups", g}})).find("'gap_height' is not a length > 0"),
            std::string::npos);
  g = quick_groups();
  g[0]["empty_area_fraction_mean"] = 63.3;  // a percentage for a fraction
  EXPECT_NE(message(study_with("percent", {{"groups", g}})).find("'empty_area_fraction_mean' is 63.3"), std::string::npos);
  g = quick_groups();
  g[0]["cases"] = 2.5;
  EXPECT_NE(message(study_with("halfcase", {{"groups", g}})).find("'cases' (expected a whole number >= 0)"), std::string::npos);
  EXPECT_THROW(reference_from_json(json::array(), "study.json"), jam::IoError);
  EXPECT_THROW(reference_from_json({{"label", 3}, {"groups", json::array()}}, "study.json"), jam::IoError);
}

}  // namespace test_reference_study
