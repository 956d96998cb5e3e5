// What the reports and `jamscope pool` read back from a case folder: the input is cut at
// NUL bytes into analysis/summary.json, signal.csv, layer_columns.csv, layer_profile.csv
// and the case folder's case.json. The pool's case reader, the case record reader, the
// report's headline and its interactive figure's spec read them; the third part is also
// read as a CSV of measured layers (the study report's --measured).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "analysis/pool/pool_inputs.hpp"
#include "analysis/formats/case_record.hpp"
#include "analysis/report/case_explorer.hpp"
#include "analysis/report/case_report.hpp"
#include "analysis/report/measured_layers.hpp"
#include "sim/schema/errors.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = jam::fuzz::split_parts(data, size, 5);
  static const char* names[] = {"summary.json", "signal.csv", "layer_columns.csv", "layer_profile.csv"};
  const fs::path case_dir = jam::fuzz::scratch_dir() / "case";
  const fs::path analysis = case_dir / "analysis";
  fs::create_directories(analysis);
  for (int i = 0; i < 4; ++i) {
    // An empty part stands for a file that is not there.
    if (parts[i].empty()) {
      fs::remove(analysis / names[i]);
    } else {
      jam::fuzz::write_scratch(std::string("case/analysis/") + names[i], parts[i]);
    }
  }
  jam::fuzz::write_scratch("case/case.json", parts[4]);
  try {
    (void)jam::pool::read_pool_case(analysis, "fuzz");
  } catch (const jam::Error&) {
  }
  try {
    const std::optional<jam::formats::CaseRecord> r = jam::formats::read_case_record(case_dir);
    const nlohmann::json summary = jam::report::read_summary(case_dir);
    if (r) (void)jam::report::headline(*r, summary);
    (void)jam::report::case_explorer_spec(case_dir, summary).dump();
  } catch (const jam::Error&) {
  }
  try {
    (void)jam::report::read_measured_layers(jam::fuzz::write_scratch("measured.csv", parts[2]));
  } catch (const jam::Error&) {
  }
  return 0;
}
