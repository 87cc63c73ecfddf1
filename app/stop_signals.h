#pragma once
// StopSignals — while alive, SIGINT and SIGTERM no longer kill the process:
// they set a stop flag (which `hopper run` hands to the engine, and which
// `hopper reproduce` checks between its runs) and record the signal; the
// previous handlers come back after. SA_RESETHAND: a second Ctrl-C kills. No
// SA_RESTART: a blocking waitpid returns EINTR, so a waiting loop sees the
// flag at once. A handler, not SIG_IGN: exec resets it, so spawned `hopper`
// children keep their own handling.
//
//   {
//     StopSignals signals;
//     sim.run(sink, &StopSignals::flag());
//   }
//   if (StopSignals::signal()) ...  // the run was stopped by a signal
#include <signal.h>

#include <atomic>

namespace hopperflow::app {

class StopSignals {
 public:
  StopSignals() {
    flag_ = false;
    signal_ = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Set by the signals (and by whoever else wants the work to stop).
  static std::atomic<bool>& flag() { return flag_; }
  // The signal received since the last StopSignals was made, 0 if none (kept after it is gone).
  static int signal() { return signal_.load(); }

 private:
  // Constant-initialised, lock-free atomics: safe to touch from the handler.
  static inline std::atomic<bool> flag_{false};
  static inline std::atomic<int> signal_{0};
  static void on_signal(int sig) {
    signal_.store(sig);
    flag_.store(true);
  }
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace hopperflow::app
