#pragma once
// The process's floating-point mode for tensor work. Subnormal floats (|x| < 1.2e-38) cost a
// microcode assist per operation on Intel CPUs: parameters that weight decay drives towards
// zero, or ReLU-dead inputs' weights, become subnormal during training, and every convolution
// and matrix product that reads them slows down (measured: the multi-room config fell from 200
// to 70 pairs/s over 5000 steps on a 2.6 GHz Xeon, with 59% of the weights subnormal; AMD's
// cores take no such penalty). flush_subnormals() sets the SSE control register's
// flush-to-zero and denormals-are-zero bits, so subnormal results become 0 and subnormal inputs
// read as 0 (what PyTorch's torch.set_flush_denormal(True) does). Values that small change no
// result a model or a metric could show.
//
// The bits are per thread, and a new thread inherits its creator's (pthread_create), so this
// is called once at the start of main(), before torch's thread pools and the loader threads
// exist. The environment variable RPR_FLUSH_SUBNORMALS=0 leaves the mode as it is.

#include <string>

namespace rpr {

struct FloatMode {
  bool applied = false;  // false: not x86 with SSE, or switched off by RPR_FLUSH_SUBNORMALS=0
  std::string detail;    // what was set, for the log
};

// Sets the calling thread's mode (idempotent).
FloatMode flush_subnormals();

// Whether the calling thread flushes subnormals (both bits set).
bool flushes_subnormals();

}  // namespace rpr
