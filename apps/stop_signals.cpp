#include "apps/stop_signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace jam::app {

namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
// The policy, as the handler reads it (set before the handler is installed).
std::atomic<bool> g_second_aborts{true};
std::atomic<const char*> g_message{nullptr};

extern "C" void on_stop_signal(int sig) {
  if (g_stop_signal.exchange(sig) != 0 && g_second_aborts.load()) {
    // The last checkpoint and every flushed frame survive, so --resume still works.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  if (const char* m = g_message.load()) {
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, m, std::strlen(m));
  }
}

}  // namespace

StopSignals::StopSignals(const StopPolicy& policy) : policy_(policy) {
  g_stop_signal.store(0);
  g_second_aborts.store(policy.second_aborts);
  g_message.store(policy.message);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);  // no SA_RESTART: a waitpid or a sleep returns EINTR at once
  sigaction(SIGINT, nullptr, &old_int_);
  if (!(policy.keep_ignored_interrupt && old_int_.sa_handler == SIG_IGN)) sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, &old_term_);
  if (policy.hangup) sigaction(SIGHUP, &sa, &old_hup_);
  if (policy.reap_children) {
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGCHLD, &dfl, &old_chld_);
  }
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  if (policy_.hangup) sigaction(SIGHUP, &old_hup_, nullptr);
  if (policy_.reap_children) sigaction(SIGCHLD, &old_chld_, nullptr);
}

int StopSignals::requested() { return g_stop_signal.load(); }

}  // namespace jam::app
