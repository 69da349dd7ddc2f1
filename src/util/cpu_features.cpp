#include "util/cpu_features.h"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#define RPR_HAVE_CPUID 1
#endif

namespace rpr {

bool cpu_avx512() {
#if defined(RPR_HAVE_CPUID)
  // __builtin_cpu_supports also checks that the OS saves the AVX-512 registers (XGETBV).
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

CpuBf16 cpu_bf16() {
  CpuBf16 result;
#if defined(RPR_HAVE_CPUID)
  if (!cpu_avx512()) {
    result.detail = "no AVX-512 BW/VL/DQ";
    return result;
  }
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid_max(0, nullptr) < 7) {
    result.detail = "no cpuid leaf 7";
    return result;
  }
  __cpuid_count(7, 0, eax, ebx, ecx, edx);
  const bool amx_bf16 = (edx >> 22) & 1u;  // leaf 7.0 EDX bit 22
  const unsigned max_subleaf = eax;
  bool avx512_bf16 = false;
  if (max_subleaf >= 1) {
    __cpuid_count(7, 1, eax, ebx, ecx, edx);
    avx512_bf16 = (eax >> 5) & 1u;  // leaf 7.1 EAX bit 5
  }
  result.native = amx_bf16 || avx512_bf16;
  if (amx_bf16) result.detail = "AMX-BF16";
  if (avx512_bf16) result.detail += result.detail.empty() ? "AVX512_BF16" : ", AVX512_BF16";
  if (!result.native) result.detail = "AVX-512 without bfloat16 instructions";
#else
  result.detail = "not x86";
#endif
  return result;
}

}  // namespace rpr
