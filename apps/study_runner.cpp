#include "apps/study_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <toml++/toml.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "analysis/report/case_report.hpp"
#include "analysis/report/study_report.hpp"
#include "apps/case_runner.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"
#include "sim/schema/io_message.hpp"

extern char** environ;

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

// ------------------------------------------------------------------ signals

std::atomic<int> g_study_stop{0};
extern "C" void on_study_stop(int sig) { g_study_stop.store(sig); }

class StudySignals {
 public:
  StudySignals() {
    struct sigaction sa {};
    sa.sa_handler = on_study_stop;
    sigemptyset(&sa.sa_mask);  // no SA_RESTART: waitpid returns EINTR at once
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
    sigaction(SIGHUP, &sa, &old_hup_);  // the terminal closed: stop the cases at a checkpoint too
    // An inherited "ignore SIGCHLD" would let the children vanish unreaped.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGCHLD, &dfl, &old_chld_);
  }
  ~StudySignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGHUP, &old_hup_, nullptr);
    sigaction(SIGCHLD, &old_chld_, nullptr);
  }
  StudySignals(const StudySignals&) = delete;
  StudySignals& operator=(const StudySignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {}, old_hup_ {}, old_chld_ {};
};

// ------------------------------------------------------------------ children

std::vector<std::string> run_args(const report::CaseSpec& s, const fs::path& dir, int threads) {
  std::vector<std::string> a = {"jamscope", "run", "--preset", s.preset, "--gap", schema::number_text(s.gap_height),
                                "--base", s.base, "--seed", std::to_string(s.seed), "--out", dir.string(),
                                "--threads", std::to_string(threads), "--quiet"};
  for (const auto& x : s.sets) {
    a.push_back("--set");
    a.push_back(x);
  }
  return a;
}

// Starts `self args` in its own process group (a Ctrl-C at the terminal
// reaches the study only, which passes it on once), output appended to log.
pid_t spawn_case(const std::string& self, const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&at, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, self.c_str(), &fa, &at, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  if (rc != 0) throw IoError(self + ": cannot start a case (" + std::strerror(rc) + ")");
  return pid;
}

std::string log_tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string l; std::getline(in, l);) all.push_back(l);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += all[i] + "\n";
  return out;
}

struct Entry {
  report::CaseSpec spec;
  fs::path dir;
  int attempts = 0;  // this session
  bool done = false, failed = false;
};

std::string fixed(double v, int d) { return report::fixed(v, d); }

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
  if (plan.gaps.empty() == plan.gaps_d90.empty())
    throw ConfigError("study", "gaps", "give the gap heights either in metres (gaps) or in D90 (gaps_d90)");
  if (plan.bases.empty() || plan.seeds.empty()) throw ConfigError("study", "bases", "expected at least one base and one seed");
  if (plan.jobs < 1) throw ConfigError("study", "jobs", "expected >= 1");
  // Read before any case runs: a bad file must not wait for hours of simulation to be found.
  // Without --measured, a resumed study keeps the measured layers of its last report.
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
  schema::require_output_folder(dir, "write the study");
  schema::require_output_folder(dir / "cases", "write the study's cases");
  std::error_code ec;

  // The matrix; each case checked on its own, so an impossible one fails alone.
  std::vector<Entry> entries;
  for (const auto& base : plan.bases) {
    const std::vector<double>& gs = plan.gaps.empty() ? plan.gaps_d90 : plan.gaps;
    for (const double g : gs) {
      for (const auto seed : plan.seeds) {
        Entry e;
        e.spec = {plan.preset, g, base, seed, plan.sets};
        if (!plan.gaps_d90.empty()) {
          try {
            report::CaseSpec probe = e.spec;
            probe.gap_height = 1.0;
            e.spec.gap_height = g * heap_d90(spreading_case_of(probe));
          } catch (const std::exception&) {
            // Reported with the case below.
          }
        }
        e.dir = dir / "cases" / report::case_name(e.spec);
        entries.push_back(e);
      }
    }
  }

  // Two entries with one folder would share a dump; a folder holding another
  // case (another preset or --set) would be taken for this one.
  for (std::size_t i = 0; i < entries.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (entries[i].dir == entries[j].dir)
        throw ConfigError("study", "gaps, bases, seeds",
                          "case " + report::case_name(entries[i].spec) + " appears twice (equal gaps or seeds?)");
    const auto rec = report::read_case_record(entries[i].dir);
    if (rec && !(rec->spec == entries[i].spec)) {
      throw IoError((entries[i].dir / "case.json").string() + ": holds another case (preset " + rec->spec.preset +
                    ", " + std::to_string(rec->spec.sets.size()) +
                    " --set values) than this study asks for; choose another --out or remove the folder");
    }
    entries[i].done = rec && rec->state == "done";  // the same case (checked above), finished before
  }

  StudyOutcome out;
  out.cases = entries.size();
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    Entry& e = entries[i];
    try {
      const SpreadingCase c = spreading_case_of(e.spec);
      (void)c;
    } catch (const std::exception& ex) {
      fs::create_directories(e.dir, ec);
      report::CaseRecord r;
      r.spec = e.spec;
      r.failed = true;
      r.error = std::string("impossible case: ") + ex.what();
      report::write_case_record(e.dir, r);
      e.failed = true;
      std::printf("jamscope study: %s: %s\n", report::case_name(e.spec).c_str(), r.error->c_str());
      continue;
    }
    if (!e.done) queue.push_back(i);
  }
  const std::size_t already = static_cast<std::size_t>(std::count_if(entries.begin(), entries.end(), [](const Entry& e) { return e.done; }));
  std::printf("jamscope study: %zu cases (%zu done before, %zu to run, %d at a time, %d thread%s each) in %s\n",
              entries.size(), already, queue.size(), plan.jobs, plan.threads, plan.threads == 1 ? "" : "s",
              dir.string().c_str());
  std::fflush(stdout);

  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::map<pid_t, std::pair<std::size_t, clock::time_point>> running;
  std::vector<double> durations;
  std::size_t next = 0;
  g_study_stop.store(0);
  // Should anything throw while cases run, they are stopped (at a checkpoint)
  // and reaped before the error leaves: no child outlives the study.
  struct Reaper {
    std::map<pid_t, std::pair<std::size_t, clock::time_point>>& running;
    ~Reaper() {
      for (const auto& [pid, info] : running) ::kill(pid, SIGINT);
      for (const auto& [pid, info] : running) {
        int st = 0;
        while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
        }
      }
    }
  } reaper{running};
  {
    StudySignals signals;
    bool forwarded = false;
    while ((next < queue.size() && g_study_stop.load() == 0) || !running.empty()) {
      while (g_study_stop.load() == 0 && next < queue.size() && running.size() < static_cast<std::size_t>(plan.jobs)) {
        Entry& e = entries[queue[next++]];
        fs::create_directories(e.dir, ec);
        ++e.attempts;
        const pid_t pid = spawn_case(self, run_args(e.spec, e.dir, plan.threads), e.dir / "log.txt");
        running[pid] = {static_cast<std::size_t>(&e - entries.data()), clock::now()};
        std::printf("  started  %-34s (attempt %d)\n", report::case_name(e.spec).c_str(), e.attempts);
        std::fflush(stdout);
      }
      if (g_study_stop.load() != 0 && !forwarded) {
        for (const auto& [pid, info] : running) ::kill(pid, SIGINT);
        forwarded = true;
        std::printf("jamscope study: stopping: the running cases finish their step and save a checkpoint\n");
        std::fflush(stdout);
      }
      // Polled, so a stop request is seen within 50 ms whenever it lands.
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid < 0 && errno != EINTR)
        throw IoError(std::string("jamscope study: waiting for the cases failed (") + std::strerror(errno) + ")");
      if (pid <= 0) {
        ::usleep(50000);
        continue;
      }
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      Entry& e = entries[it->second.first];
      const double secs = std::chrono::duration<double>(clock::now() - it->second.second).count();
      running.erase(it);
      // A case counts by what it recorded: a signal that lands after its
      // case.json says "done" (while it prints its headline) changes nothing.
      const auto rec = report::read_case_record(e.dir);
      const bool ok = (WIFEXITED(status) && WEXITSTATUS(status) == 0 && rec && rec->spec == e.spec) ||
                      (rec && rec->state == "done" && rec->spec == e.spec);
      // Stopped at a checkpoint because the study asked; a case stopped by anyone
      // else (a batch system's SIGTERM) is a failure, retried like one.
      const bool stopped = g_study_stop.load() != 0 && ((WIFEXITED(status) && WEXITSTATUS(status) == 130) ||
                                                        (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT));
      if (ok) {
        e.done = true;
        durations.push_back(secs);
        std::string empty;
        try {
          const auto s = report::read_summary(e.dir);
          empty = ", empty " + report::number_or_dash(s["layer"]["empty_area_fraction"], 100.0, 1) + " %";
        } catch (const std::exception&) {
        }
        std::printf("  done     %-34s in %.0f s%s\n", report::case_name(e.spec).c_str(), secs, empty.c_str());
      } else if (stopped) {
        std::printf("  stopped  %-34s (continues from its checkpoint next time)\n", report::case_name(e.spec).c_str());
      } else {
        const std::string why = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                                    : "exit status " + std::to_string(WEXITSTATUS(status));
        if (e.attempts <= plan.retries && g_study_stop.load() == 0) {
          std::printf("  retrying %-34s (%s; log %s)\n", report::case_name(e.spec).c_str(), why.c_str(),
                      (e.dir / "log.txt").string().c_str());
          queue.push_back(static_cast<std::size_t>(&e - entries.data()));
        } else {
          e.failed = true;
          // A crashed child may not have said so itself.
          report::CaseRecord r = report::read_case_record(e.dir).value_or(report::CaseRecord{});
          if (!(r.spec == e.spec)) r = report::CaseRecord{};
          r.spec = e.spec;
          r.failed = true;
          if (!r.error) r.error = why + ": " + log_tail(e.dir / "log.txt", 3);
          report::write_case_record(e.dir, r);
          std::printf("  FAILED   %-34s (%s): %s\n", report::case_name(e.spec).c_str(), why.c_str(), r.error->c_str());
        }
      }
      const std::size_t n_done = static_cast<std::size_t>(std::count_if(entries.begin(), entries.end(), [](const Entry& x) { return x.done; }));
      const std::size_t n_failed = static_cast<std::size_t>(std::count_if(entries.begin(), entries.end(), [](const Entry& x) { return x.failed; }));
      const double elapsed = std::chrono::duration<double>(clock::now() - t0).count();
      const std::size_t left = entries.size() - n_done - n_failed;
      std::string eta = "-";
      if (!durations.empty() && left > 0) {
        double mean = 0.0;
        for (double d : durations) mean += d;
        mean /= static_cast<double>(durations.size());
        eta = fixed(mean * std::ceil(static_cast<double>(left) / plan.jobs), 0) + " s";
      }
      std::printf("  [%zu/%zu done, %zu running, %zu failed] %.0f s elapsed, ETA %s\n", n_done, entries.size(),
                  running.size(), n_failed, elapsed, eta.c_str());
      std::fflush(stdout);
    }
  }
  out.interrupted = g_study_stop.load() != 0;
  for (const Entry& e : entries) {
    out.done += e.done ? 1u : 0u;
    out.failed += e.failed ? 1u : 0u;
  }
  std::vector<fs::path> dirs;
  for (const Entry& e : entries) dirs.push_back(e.dir);
  const std::string title = plan.title.empty() ? "jamscope study: " + plan.preset + " preset, " +
                                                     std::to_string(entries.size()) + " cases"
                                               : plan.title;
  out.report = report::write_study_report(dir, dirs, title, measured).html;
  return out;
}

}  // namespace jam::app
