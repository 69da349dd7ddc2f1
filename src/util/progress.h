#pragma once
// Progress display for long work: a bar with rate and ETA redrawn in place on a terminal,
// plain periodic lines ("label: 40% (400/1000), 2.1 s elapsed, ETA 3.2 s") otherwise.
// Thread-safe: add() may be called from worker threads.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace rpr {

// Wall time of a command's phases, for one log line ("phases: read 1.20 s, mine 3.40 s") that
// the benchmark scripts print.
class PhaseTimer {
 public:
  PhaseTimer();
  // The time since the previous mark (or the construction) is `phase`'s; a phase marked twice
  // adds up.
  void mark(const std::string& phase);
  // "read 1.20 s, mine 3.40 s, total 4.60 s; peak memory after read 310 MiB, after mine ...".
  std::string summary() const;

 private:
  struct Phase {
    std::string name;
    double seconds = 0.0;
    long peak_kib = -1;  // the process's peak resident memory when the phase ended (-1: unknown)
  };
  std::chrono::steady_clock::time_point start_, last_;
  std::vector<Phase> phases_;
};

// The process's peak resident memory so far in KiB (VmHWM of /proc/self/status); -1 where the
// system does not say.
long peak_resident_kib();

class Progress {
 public:
  // total: the number of units of work; out: where to draw (stderr by default).
  // enabled = false makes every call a no-op (quiet mode, tests).
  Progress(std::string label, uint64_t total, bool enabled = true, std::FILE* out = stderr);
  ~Progress();

  // Adds `done` completed units and redraws when due (at most ~10 Hz on a terminal, every
  // 10% or 10 s otherwise).
  void add(uint64_t done = 1);
  // Draws the final state once (idempotent).
  void finish();
  // Text shown after the counts from the next redraw on (e.g. "step 120/2400, loss 0.4618").
  void set_note(std::string note);

  uint64_t done() const { return done_.load(); }

  // Formats seconds as "12.3 s", "4m05s" or "1h02m".
  static std::string format_duration(double seconds);

 private:
  void draw(bool final_line);

  std::string label_;
  std::string note_;  // guarded by mutex_
  uint64_t total_;
  bool enabled_;
  std::FILE* out_;
  bool tty_;
  std::atomic<uint64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  int last_decile_ = -1;
  bool finished_ = false;
};

}  // namespace rpr
