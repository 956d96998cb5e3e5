#include "apps/study_runner.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "analysis/report/case_report.hpp"
#include "analysis/report/study_report.hpp"
#include "apps/case_runner.hpp"
#include "apps/child_jobs.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"
#include "sim/schema/io_message.hpp"

namespace jam::app {

namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------------ the study file

template <class T>
std::vector<T> array_of(const toml::table& t, const char* key, const std::string& file) {
  std::vector<T> out;
  const toml::node* n = t.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) throw ConfigError(file, key, "expected an array");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    if constexpr (std::is_same_v<T, std::string>) {
      if (!e.is_string()) throw ConfigError(file, std::string(key) + "[" + std::to_string(i) + "]", "expected a string");
      out.push_back(e.as_string()->get());
    } else if constexpr (std::is_same_v<T, double>) {
      if (!e.is_number()) throw ConfigError(file, std::string(key) + "[" + std::to_string(i) + "]", "expected a number");
      out.push_back(e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get());
    } else {
      if (!e.is_integer()) throw ConfigError(file, std::string(key) + "[" + std::to_string(i) + "]", "expected an integer");
      out.push_back(e.as_integer()->get());
    }
  }
  return out;
}

// ------------------------------------------------------------------ children

std::vector<std::string> run_args(const formats::CaseSpec& s, const fs::path& dir, int threads) {
  std::vector<std::string> a = {"jamscope", "run", "--preset", s.preset, "--gap", schema::number_text(s.gap_height),
                                "--base", s.base, "--seed", std::to_string(s.seed), "--out", dir.string(),
                                "--threads", std::to_string(threads), "--quiet"};
  for (const auto& x : s.sets) {
    a.push_back("--set");
    a.push_back(x);
  }
  return a;
}

// Where a case of the matrix stands. to_run: not finished (never started, interrupted or
// failed in an earlier sitting); done: its case.json says so; failed: impossible before any
// work, or failed on every attempt.
enum class CaseState { to_run, done, failed };

struct Entry {
  formats::CaseSpec spec;
  fs::path dir;
  CaseState state = CaseState::to_run;
};

void validate_plan(const StudyPlan& plan) {
  if (plan.gaps.empty() == plan.gaps_d90.empty())
    throw ConfigError("study", "gaps", "give the gap heights either in metres (gaps) or in D90 (gaps_d90)");
  if (plan.bases.empty() || plan.seeds.empty()) throw ConfigError("study", "bases", "expected at least one base and one seed");
  if (plan.jobs < 1) throw ConfigError("study", "jobs", "expected >= 1");
}

// A resumed study keeps the study its last report drew beside (jamscope report --beside).
std::optional<report::ReferenceStudy> reference_of(const fs::path& dir) {
  std::ifstream last(dir / "study.json");
  if (!last) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(last, nullptr, false);
  if (!j.is_object() || !j.contains("reference")) return std::nullopt;
  return report::reference_from_json(j["reference"], (dir / "study.json").string());
}

// Read before any case runs: a bad file must not wait for hours of simulation to be found.
// Without --measured, a resumed study keeps the measured layers of its last report.
std::vector<report::MeasuredLayer> measured_layers_of(const StudyPlan& plan, const fs::path& dir) {
  std::vector<report::MeasuredLayer> measured;
  if (!plan.measured.empty()) {
    measured = report::read_measured_layers(plan.measured);
  } else if (std::ifstream last(dir / "study.json"); last) {
    const nlohmann::json j = nlohmann::json::parse(last, nullptr, false);
    if (j.is_object() && j.contains("measured")) {
      measured = report::measured_from_json(j["measured"], (dir / "study.json").string());
    } else if (!j.is_object()) {
      std::fprintf(stderr, "jamscope study: note: %s is not JSON: the measured layers of its last report (if any) are "
                   "not kept; give --measured again\n", (dir / "study.json").string().c_str());
    }
  }
  return measured;
}

// The matrix bases x gaps x seeds, gaps in D90 turned into metres by each case's heap.
std::vector<Entry> expand_matrix(const StudyPlan& plan, const fs::path& dir) {
  std::vector<Entry> entries;
  for (const auto& base : plan.bases) {
    const std::vector<double>& gs = plan.gaps.empty() ? plan.gaps_d90 : plan.gaps;
    for (const double g : gs) {
      for (const auto seed : plan.seeds) {
        Entry e;
        e.spec = {plan.preset, g, base, seed, plan.sets};
        if (!plan.gaps_d90.empty()) {
          try {
            formats::CaseSpec probe = e.spec;
            probe.gap_height = 1.0;
            e.spec.gap_height = g * heap_d90(spreading_case_of(probe));
          } catch (const std::exception&) {
            // Reported with the case (mark_impossible).
          }
        }
        e.dir = dir / "cases" / formats::case_name(e.spec);
        entries.push_back(e);
      }
    }
  }
  return entries;
}

// Against what the folders already hold: two entries with one folder would share a dump; a
// folder holding another case (another preset or --set) would be taken for this one; a case
// whose record says done was finished in an earlier sitting.
void reconcile_records(std::vector<Entry>& entries) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (entries[i].dir == entries[j].dir)
        throw ConfigError("study", "gaps, bases, seeds",
                          "case " + formats::case_name(entries[i].spec) + " appears twice (equal gaps or seeds?)");
    const auto rec = formats::read_case_record(entries[i].dir);
    if (rec && !(rec->spec == entries[i].spec)) {
      throw IoError((entries[i].dir / "case.json").string() + ": holds another case (preset " + rec->spec.preset +
                    ", " + std::to_string(rec->spec.sets.size()) +
                    " --set values) than this study asks for; choose another --out or remove the folder");
    }
    if (rec && rec->state == "done") entries[i].state = CaseState::done;
  }
}

// Each case checked on its own, before any work: an impossible one fails alone, recorded.
void mark_impossible(std::vector<Entry>& entries) {
  for (Entry& e : entries) {
    try {
      (void)spreading_case_of(e.spec);
    } catch (const std::exception& ex) {
      std::error_code ec;
      fs::create_directories(e.dir, ec);
      formats::CaseRecord r;
      r.spec = e.spec;
      r.failed = true;
      r.error = std::string("impossible case: ") + ex.what();
      formats::write_case_record(e.dir, r);
      e.state = CaseState::failed;
      std::printf("jamscope study: %s: %s\n", formats::case_name(e.spec).c_str(), r.error->c_str());
    }
  }
}

// The cases to run as child processes, `plan.jobs` at a time (child_jobs.hpp); true when
// interrupted. Each entry's state is what its process and record say at the end.
bool run_cases(std::vector<Entry>& entries, const StudyPlan& plan, const fs::path& dir, const std::string& self) {
  std::vector<std::size_t> queue;
  std::vector<ChildJob> jobs;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    if (e.state == CaseState::to_run) queue.push_back(i);
    ChildJob j;
    j.name = formats::case_name(e.spec);
    j.args = run_args(e.spec, e.dir, plan.threads);
    j.dir = e.dir;
    j.done = e.state == CaseState::done;
    j.failed = e.state == CaseState::failed;
    jobs.push_back(j);
  }
  const std::size_t already = static_cast<std::size_t>(
      std::count_if(entries.begin(), entries.end(), [](const Entry& e) { return e.state == CaseState::done; }));
  std::printf("jamscope study: %zu cases (%zu done before, %zu to run, %d at a time, %d thread%s each) in %s\n",
              entries.size(), already, queue.size(), plan.jobs, plan.threads, plan.threads == 1 ? "" : "s",
              dir.string().c_str());
  std::fflush(stdout);
  ChildJobHooks hooks;
  hooks.succeeded = [&](const ChildJob& j, bool exited_ok) {
    const Entry& e = entries[static_cast<std::size_t>(&j - jobs.data())];
    const auto rec = formats::read_case_record(e.dir);
    return (exited_ok && rec && rec->spec == e.spec) || (rec && rec->state == "done" && rec->spec == e.spec);
  };
  hooks.done_note = [&](const ChildJob& j) -> std::string {
    try {
      const auto s = report::read_summary(j.dir);
      return ", empty " + report::number_or_dash(s["layer"]["empty_area_fraction"], 100.0, 1) + " %";
    } catch (const std::exception&) {
      return "";
    }
  };
  hooks.record_failure = [&](const ChildJob& j, const std::string& why) {
    const Entry& e = entries[static_cast<std::size_t>(&j - jobs.data())];
    // A crashed child may not have said so itself.
    formats::CaseRecord r = formats::read_case_record(e.dir).value_or(formats::CaseRecord{});
    if (!(r.spec == e.spec)) r = formats::CaseRecord{};
    r.spec = e.spec;
    r.failed = true;
    if (!r.error) r.error = why;
    formats::write_case_record(e.dir, r);
    return *r.error;
  };
  const bool interrupted = run_child_jobs(jobs, queue, self, plan.jobs, plan.retries, hooks);
  for (std::size_t i = 0; i < entries.size(); ++i)
    entries[i].state = jobs[i].done ? CaseState::done : jobs[i].failed ? CaseState::failed : CaseState::to_run;
  return interrupted;
}

}  // namespace

StudyPlan load_study_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read the study file (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_study_text(text.str(), path);
}

StudyPlan parse_study_text(const std::string& text, const std::string& path) {
  toml::table t;
  try {
    t = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(path, "line " + std::to_string(where.line) + ", column " + std::to_string(where.column),
                      std::string(e.description()));
  }
  StudyPlan p;
  static const char* known[] = {"preset", "gaps", "gaps_d90", "bases", "seeds", "jobs", "threads", "retries", "title", "set"};
  for (const auto& entry : t) {
    const std::string key(entry.first.str());
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      throw ConfigError(path, key,
                        "unknown key; expected preset, gaps, gaps_d90, bases, seeds, jobs, threads, retries, title or [set]");
  }
  // Present keys must have their type: a quoted number or a wrong type is an error, not a default.
  auto integer = [&](const char* key, int& into, int min) {
    const toml::node* n = t.get(key);
    if (!n) return;
    if (!n->is_integer() || n->as_integer()->get() < min)
      throw ConfigError(path, key, "expected an integer >= " + std::to_string(min));
    into = static_cast<int>(n->as_integer()->get());
  };
  auto string_key = [&](const char* key, std::string& into) {
    const toml::node* n = t.get(key);
    if (!n) return;
    if (!n->is_string()) throw ConfigError(path, key, "expected a string");
    into = n->as_string()->get();
  };
  if (t.contains("set") && !t["set"].is_table()) throw ConfigError(path, "set", "expected a table ([set])");
  string_key("preset", p.preset);
  p.gaps = array_of<double>(t, "gaps", path);
  p.gaps_d90 = array_of<double>(t, "gaps_d90", path);
  if (t.contains("bases")) p.bases = array_of<std::string>(t, "bases", path);
  if (t.contains("seeds")) p.seeds = array_of<std::int64_t>(t, "seeds", path);
  integer("jobs", p.jobs, 1);
  integer("threads", p.threads, 0);
  integer("retries", p.retries, 0);
  string_key("title", p.title);
  if (const toml::table* s = t["set"].as_table()) {
    for (const auto& [k, v] : *s) {
      std::ostringstream val;
      if (v.is_string()) {
        val << v.as_string()->get();
      } else if (v.is_integer()) {
        val << v.as_integer()->get();
      } else if (v.is_floating_point()) {
        val << schema::number_text(v.as_floating_point()->get());
      } else {
        throw ConfigError(path, "set." + std::string(k.str()), "expected a number or a string");
      }
      p.sets.push_back(std::string(k.str()) + "=" + val.str());
    }
  }
  return p;
}

StudyOutcome run_study(const StudyPlan& plan, const fs::path& dir, const std::string& self) {
  validate_plan(plan);
  const std::vector<report::MeasuredLayer> measured = measured_layers_of(plan, dir);
  const std::optional<report::ReferenceStudy> reference = reference_of(dir);
  schema::require_output_folder(dir, "write the study");
  schema::require_output_folder(dir / "cases", "write the study's cases");
  std::vector<Entry> entries = expand_matrix(plan, dir);
  reconcile_records(entries);
  mark_impossible(entries);

  StudyOutcome out;
  out.cases = entries.size();
  out.interrupted = run_cases(entries, plan, dir, self);
  std::vector<fs::path> dirs;
  for (const Entry& e : entries) {
    out.done += e.state == CaseState::done ? 1u : 0u;
    out.failed += e.state == CaseState::failed ? 1u : 0u;
    dirs.push_back(e.dir);
  }
  const std::string title = plan.title.empty() ? "jamscope study: " + plan.preset + " preset, " +
                                                     std::to_string(entries.size()) + " cases"
                                               : plan.title;
  out.report = report::write_study_report(dir, dirs, title, measured, reference).html;
  return out;
}

}  // namespace jam::app
