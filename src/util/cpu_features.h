#pragma once
// What the CPU offers for lower-precision tensor work. bfloat16 convolutions and matrix
// products are fast only where the CPU has bfloat16 instructions: AVX512_BF16 (dot products,
// e.g. Intel Cooper Lake and later Xeons, AMD Zen 4) or AMX-BF16 (tile matrix units, Intel
// Sapphire Rapids and later). On other AVX-512 CPUs oneDNN emulates them, slower than float;
// without AVX-512 (BW, VL, DQ) libtorch 1.13 has no bfloat16 convolution at all.

#include <string>

namespace rpr {

struct CpuBf16 {
  bool native = false;  // AVX-512 BW/VL/DQ with AVX512_BF16 or AMX-BF16, usable by the OS
  std::string detail;   // which of them, for the log and for errors ("AMX-BF16, AVX512_BF16")
};

// Reads the CPU's feature flags (cpuid); false and "not x86" elsewhere.
CpuBf16 cpu_bf16();

// Whether the CPU has AVX-512 F/BW/VL/DQ and the OS saves its registers: oneDNN's avx512_core
// kernels, whose NHWC convolutions are the faster layout there (train.channels_last: auto).
bool cpu_avx512();

}  // namespace rpr
