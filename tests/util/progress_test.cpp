// PhaseTimer (util/progress.h): phases in the order first marked, a phase marked twice adding
// up, the total, and the process's peak memory read back from the system.
#include "util/progress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace rpr {
namespace {

double seconds_of(const std::string& summary, const std::string& phase) {
  const std::regex pattern("(^|, )" + phase + " ([0-9.]+) s");
  std::smatch m;
  if (!std::regex_search(summary, m, pattern)) return -1.0;
  return std::stod(m[2].str());
}

TEST(PhaseTimer, PhasesAddUpInTheirOrderAndGiveTheTotal) {
  PhaseTimer timer;
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  timer.mark("read");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  timer.mark("score");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  timer.mark("read");
  const std::string summary = timer.summary();
  EXPECT_LT(summary.find("read"), summary.find("score")) << summary;
  const double read = seconds_of(summary, "read");
  const double score = seconds_of(summary, "score");
  const double total = seconds_of(summary, "total");
  EXPECT_GE(read, 0.045) << summary;  // 30 + 20 ms, marked twice
  EXPECT_GE(score, 0.015) << summary;
  EXPECT_NEAR(total, read + score, 0.011) << summary;  // each printed to 0.01 s
}

TEST(PhaseTimer, PeakMemoryGrowsWithWhatIsTouched) {
  const long before = peak_resident_kib();
  ASSERT_GT(before, 0);                          // Linux: /proc/self/status has VmHWM
  std::vector<char> block(size_t{64} << 20, 1);  // 64 MiB touched
  const long after = peak_resident_kib();
  EXPECT_GE(after, before);
  EXPECT_GE(after, static_cast<long>(block.size() / 1024) - 1024);
  PhaseTimer timer;
  timer.mark("touch");
  EXPECT_NE(timer.summary().find("peak memory after touch"), std::string::npos);
}

}  // namespace
}  // namespace rpr
