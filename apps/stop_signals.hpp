#pragma once
// The one signal guard of the command line: while a StopSignals lives, SIGINT and SIGTERM
// (and SIGHUP when asked) do not end the program but ask it to stop at the next safe point
// (a run between two steps, a study between two child processes); requested() says which
// signal asked. The old handlers come back when it goes.
//
// The one piece of global state in jamscope: a signal handler cannot reach the program's
// objects, and may only touch a lock-free atomic.
#include <signal.h>

namespace jam::app {

struct StopPolicy {
  // SIGHUP too: the terminal closed (a study stops its cases at a checkpoint then).
  bool hangup = false;
  // A second signal ends the program at once (the user does not want to wait for the step).
  bool second_aborts = true;
  // A SIGINT the shell set to be ignored (a background job of a script) stays ignored, as
  // the convention for programs that catch it asks; SIGTERM is always caught.
  bool keep_ignored_interrupt = true;
  // SIGCHLD back to its default: an inherited "ignore" would let children vanish unreaped.
  bool reap_children = false;
  // Written to stderr at the first signal (async-signal-safe), or nothing.
  const char* message = nullptr;
};

class StopSignals {
 public:
  explicit StopSignals(const StopPolicy& policy);
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  // The signal that asked to stop; 0: none yet.
  static int requested();

 private:
  StopPolicy policy_;
  struct sigaction old_int_ {}, old_term_ {}, old_hup_ {}, old_chld_ {};
};

}  // namespace jam::app
