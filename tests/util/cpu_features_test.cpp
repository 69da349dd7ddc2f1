// cpu_bf16() against the kernel's own reading of the CPU (/proc/cpuinfo's flags line), an
// independent decoding of the same cpuid bits.
#include "util/cpu_features.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace rpr {
namespace {

// The first "flags" line of /proc/cpuinfo as a set; empty where there is none (not Linux x86).
std::set<std::string> cpuinfo_flags() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("flags", 0) != 0) continue;
    std::istringstream words(line.substr(line.find(':') + 1));
    std::set<std::string> flags;
    for (std::string word; words >> word;) flags.insert(word);
    return flags;
  }
  return {};
}

TEST(CpuFeatures, Bf16AgreesWithTheKernelsFlags) {
  const std::set<std::string> flags = cpuinfo_flags();
  if (flags.empty()) GTEST_SKIP() << "no flags line in /proc/cpuinfo";
  const bool avx512 = flags.count("avx512bw") && flags.count("avx512vl") && flags.count("avx512dq");
  const bool bf16 = flags.count("avx512_bf16") || flags.count("amx_bf16");
  const CpuBf16 cpu = cpu_bf16();
  EXPECT_EQ(cpu.native, avx512 && bf16) << cpu.detail;
  EXPECT_FALSE(cpu.detail.empty());
  if (flags.count("amx_bf16") && avx512) {
    EXPECT_NE(cpu.detail.find("AMX-BF16"), std::string::npos) << cpu.detail;
  }
  if (flags.count("avx512_bf16") && avx512) {
    EXPECT_NE(cpu.detail.find("AVX512_BF16"), std::string::npos) << cpu.detail;
  }
}

}  // namespace
}  // namespace rpr
