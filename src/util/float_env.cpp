#include "util/float_env.h"

#include <cstdlib>
#include <cstring>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define RPR_HAVE_MXCSR 1
#endif

namespace rpr {
namespace {

#if defined(RPR_HAVE_MXCSR)
constexpr unsigned kFlushToZero = 0x8000;       // MXCSR bit 15 (FTZ)
constexpr unsigned kDenormalsAreZero = 0x0040;  // MXCSR bit 6 (DAZ)
#endif

}  // namespace

FloatMode flush_subnormals() {
  FloatMode mode;
  const char* env = std::getenv("RPR_FLUSH_SUBNORMALS");
  if (env != nullptr && std::strcmp(env, "0") == 0) {
    mode.detail = "RPR_FLUSH_SUBNORMALS=0: floating-point mode left as it is";
    return mode;
  }
#if defined(RPR_HAVE_MXCSR)
  _mm_setcsr(_mm_getcsr() | kFlushToZero | kDenormalsAreZero);
  mode.applied = true;
  mode.detail = "SSE flush-to-zero and denormals-are-zero";
#else
  mode.detail = "no SSE control register: subnormals kept";
#endif
  return mode;
}

bool flushes_subnormals() {
#if defined(RPR_HAVE_MXCSR)
  const unsigned both = kFlushToZero | kDenormalsAreZero;
  return (_mm_getcsr() & both) == both;
#else
  return false;
#endif
}

}  // namespace rpr
