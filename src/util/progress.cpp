#include "util/progress.h"

#include <unistd.h>

#include <cmath>

namespace rpr {

Progress::Progress(std::string label, uint64_t total, bool enabled, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      out_(out),
      tty_(enabled && ::isatty(::fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { finish(); }

std::string Progress::format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buffer[32];
  if (seconds < 60) {
    std::snprintf(buffer, sizeof(buffer), "%.1f s", seconds);
  } else if (seconds < 3600) {
    const int s = static_cast<int>(seconds);
    std::snprintf(buffer, sizeof(buffer), "%dm%02ds", s / 60, s % 60);
  } else {
    const int m = static_cast<int>(seconds / 60);
    std::snprintf(buffer, sizeof(buffer), "%dh%02dm", m / 60, m % 60);
  }
  return buffer;
}

void Progress::add(uint64_t done) {
  if (!enabled_) return;
  const uint64_t now_done = done_.fetch_add(done) + done;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  const double since_draw = std::chrono::duration<double>(now - last_draw_).count();
  if (tty_) {
    if (since_draw < 0.1) return;
  } else {
    const int decile = total_ > 0 ? static_cast<int>(10 * now_done / total_) : 0;
    if (decile == last_decile_ && since_draw < 10.0) return;
    last_decile_ = decile;
  }
  last_draw_ = now;
  draw(false);
}

void Progress::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw(true);
}

void Progress::set_note(std::string note) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  note_ = std::move(note);
}

void Progress::draw(bool final_line) {
  const uint64_t done = std::min(done_.load(), total_ > 0 ? total_ : done_.load());
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : NAN;
  const std::string tail = final_line
                               ? "done in " + format_duration(elapsed)
                               : format_duration(elapsed) + " elapsed, ETA " + format_duration(eta);
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\r%s [%s] %3d%% (%llu/%llu)%s%s %s\x1b[K%s", label_.c_str(), bar.c_str(),
                 static_cast<int>(100 * fraction), static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), note_.empty() ? "" : ", ", note_.c_str(),
                 tail.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(out_, "%s: %d%% (%llu/%llu), %s%s%s\n", label_.c_str(),
                 static_cast<int>(100 * fraction), static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), note_.c_str(), note_.empty() ? "" : ", ",
                 tail.c_str());
  }
  std::fflush(out_);
}

PhaseTimer::PhaseTimer() : start_(std::chrono::steady_clock::now()), last_(start_) {}

void PhaseTimer::mark(const std::string& phase) {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  const long peak = peak_resident_kib();
  for (Phase& p : phases_) {
    if (p.name == phase) {
      p.seconds += seconds;
      p.peak_kib = peak;
      return;
    }
  }
  phases_.push_back({phase, seconds, peak});
}

std::string PhaseTimer::summary() const {
  std::string times, peaks;
  char buffer[64];
  for (const Phase& p : phases_) {
    std::snprintf(buffer, sizeof(buffer), "%.2f s", p.seconds);
    times += (times.empty() ? "" : ", ") + p.name + " " + buffer;
    if (p.peak_kib >= 0) {
      std::snprintf(buffer, sizeof(buffer), "%ld MiB", p.peak_kib / 1024);
      peaks += (peaks.empty() ? "" : ", ") + p.name + " " + buffer;
    }
  }
  std::snprintf(buffer, sizeof(buffer), "%.2f s",
                std::chrono::duration<double>(last_ - start_).count());
  times += (times.empty() ? "" : ", ") + std::string("total ") + buffer;
  return peaks.empty() ? times : times + "; peak memory after " + peaks;
}

long peak_resident_kib() {
  std::FILE* status = std::fopen("/proc/self/status", "r");
  if (!status) return -1;
  char line[256];
  long kib = -1;
  while (std::fgets(line, sizeof(line), status)) {
    if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
  }
  std::fclose(status);
  return kib;
}

}  // namespace rpr
