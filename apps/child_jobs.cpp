#include "apps/child_jobs.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>

#include "apps/stop_signals.hpp"
#include "sim/schema/errors.hpp"

extern char** environ;

namespace jam::app {

namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------------ children

// Starts `self args` in its own process group (a Ctrl-C at the terminal
// reaches the parent only, which passes it on once), output appended to log.
pid_t spawn_job(const std::string& self, const std::vector<std::string>& args, const fs::path& log) {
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

}  // namespace

std::string self_executable() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw IoError("/proc/self/exe: cannot find the jamscope executable to run the child processes with");
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string log_tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string l; std::getline(in, l);) all.push_back(l);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += all[i] + "\n";
  return out;
}

bool run_child_jobs(std::vector<ChildJob>& jobs, std::vector<std::size_t> queue, const std::string& self,
                    int parallel, int retries, const ChildJobHooks& hooks) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::map<pid_t, std::pair<std::size_t, clock::time_point>> running;
  std::vector<double> durations;
  std::size_t next = 0;
  std::error_code ec;
  // Should anything throw while jobs run, they are stopped (at a checkpoint) and
  // reaped before the error leaves: no child outlives its parent.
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
  StopPolicy policy;
  policy.hangup = true;  // the terminal closed: stop the cases at a checkpoint too
  policy.second_aborts = false;  // the cases are told once and stop at their checkpoints
  policy.keep_ignored_interrupt = false;  // a study in the background still stops on SIGINT
  policy.reap_children = true;
  StopSignals signals(policy);
  bool forwarded = false;
  while ((next < queue.size() && StopSignals::requested() == 0) || !running.empty()) {
    while (StopSignals::requested() == 0 && next < queue.size() && running.size() < static_cast<std::size_t>(parallel)) {
      const std::size_t idx = queue[next++];
      ChildJob& e = jobs[idx];
      fs::create_directories(e.dir, ec);
      ++e.attempts;
      const pid_t pid = spawn_job(self, e.args, e.dir / "log.txt");
      running[pid] = {idx, clock::now()};
      std::printf("  started  %-34s (attempt %d)\n", e.name.c_str(), e.attempts);
      std::fflush(stdout);
    }
    if (StopSignals::requested() != 0 && !forwarded) {
      for (const auto& [pid, info] : running) ::kill(pid, SIGINT);
      forwarded = true;
      std::printf("jamscope: stopping: the running jobs finish their step and save a checkpoint\n");
      std::fflush(stdout);
    }
    // Polled, so a stop request is seen within 50 ms whenever it lands.
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno != EINTR)
      throw IoError(std::string("jamscope: waiting for the child processes failed (") + std::strerror(errno) + ")");
    if (pid <= 0) {
      ::usleep(50000);
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t idx = it->second.first;
    ChildJob& e = jobs[idx];
    const double secs = std::chrono::duration<double>(clock::now() - it->second.second).count();
    running.erase(it);
    // A job counts by what it recorded: a signal that lands after its record says
    // "done" (while it prints its headline) changes nothing.
    const bool ok = hooks.succeeded(e, WIFEXITED(status) && WEXITSTATUS(status) == 0);
    // Stopped at a checkpoint because we asked; a job stopped by anyone else (a batch
    // system's SIGTERM) is a failure, retried like one.
    const bool stopped = StopSignals::requested() != 0 && ((WIFEXITED(status) && WEXITSTATUS(status) == 130) ||
                                                     (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT));
    if (ok) {
      e.done = true;
      durations.push_back(secs);
      const std::string note = hooks.done_note ? hooks.done_note(e) : std::string();
      std::printf("  done     %-34s in %.0f s%s\n", e.name.c_str(), secs, note.c_str());
    } else if (stopped) {
      std::printf("  stopped  %-34s (continues from its checkpoint next time)\n", e.name.c_str());
    } else {
      const std::string why = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                                  : "exit status " + std::to_string(WEXITSTATUS(status));
      if (e.attempts <= retries && StopSignals::requested() == 0) {
        std::printf("  retrying %-34s (%s; log %s)\n", e.name.c_str(), why.c_str(), (e.dir / "log.txt").string().c_str());
        queue.push_back(idx);
      } else {
        e.failed = true;
        const std::string error = hooks.record_failure(e, why + ": " + log_tail(e.dir / "log.txt", 3));
        std::printf("  FAILED   %-34s (%s): %s\n", e.name.c_str(), why.c_str(), error.c_str());
      }
    }
    const auto count = [&](bool ChildJob::*flag) {
      return static_cast<std::size_t>(std::count_if(jobs.begin(), jobs.end(), [&](const ChildJob& x) { return x.*flag; }));
    };
    const std::size_t n_done = count(&ChildJob::done), n_failed = count(&ChildJob::failed);
    const double elapsed = std::chrono::duration<double>(clock::now() - t0).count();
    const std::size_t left = jobs.size() - n_done - n_failed;
    std::string eta = "-";
    if (!durations.empty() && left > 0) {
      double mean = 0.0;
      for (double d : durations) mean += d;
      mean /= static_cast<double>(durations.size());
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f s", mean * std::ceil(static_cast<double>(left) / parallel));
      eta = buf;
    }
    std::printf("  [%zu/%zu done, %zu running, %zu failed] %.0f s elapsed, ETA %s\n", n_done, jobs.size(),
                running.size(), n_failed, elapsed, eta.c_str());
    std::fflush(stdout);
  }
  return StopSignals::requested() != 0;
}

}  // namespace jam::app
