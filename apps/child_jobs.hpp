#pragma once
// Runs jobs as child `jamscope` processes, up to `parallel` at a time, each in its own
// folder with its output in DIR/log.txt. A child process keeps a crash (or an
// out-of-memory kill) of one job from taking the others down.
//   - a job that fails is retried `retries` times, then reported as failed;
//   - Ctrl-C (SIGINT/SIGTERM/SIGHUP) is passed to the running jobs, which stop at a
//     checkpoint; no new job starts; rerunning the same command continues them.
// `jamscope study` (spreading cases) and `jamscope calibrate` (funnel tests) use it.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace jam::app {

struct ChildJob {
  std::string name;               // in the progress lines
  std::vector<std::string> args;  // argv of the child, args[0] its name
  std::filesystem::path dir;      // created when started; log.txt goes there
  int attempts = 0;               // this session
  bool done = false, failed = false;
};

struct ChildJobHooks {
  // Whether the job finished, from what it recorded in its folder; `exited_ok` says
  // whether the process exited with status 0.
  std::function<bool(const ChildJob&, bool exited_ok)> succeeded;
  // A note for the "done" line (", empty 12.3 %"); may be empty.
  std::function<std::string(const ChildJob&)> done_note;
  // Records a job that failed for good (`why`: the exit status and the log's tail) and
  // returns the error to print.
  std::function<std::string(const ChildJob&, const std::string& why)> record_failure;
};

// Runs the jobs whose indices `queue` lists. Returns true when it was interrupted.
bool run_child_jobs(std::vector<ChildJob>& jobs, std::vector<std::size_t> queue, const std::string& self,
                    int parallel, int retries, const ChildJobHooks& hooks);

// This jamscope executable (/proc/self/exe), for the children to run.
std::string self_executable();

// The last `lines` lines of a log.
std::string log_tail(const std::filesystem::path& log, std::size_t lines);

}  // namespace jam::app
