// util/float_env.h: after flush_subnormals() a product below the smallest normal float is 0 and
// a subnormal operand reads as 0, in the calling thread and in threads it starts afterwards;
// RPR_FLUSH_SUBNORMALS=0 leaves subnormals as they are.
#include "util/float_env.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cstdlib>
#include <thread>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>

namespace rpr {
namespace {

// Computed at run time (volatile), so the compiler cannot fold it.
float tiny_product() {
  volatile float a = FLT_MIN;  // the smallest normal float, 1.18e-38
  volatile float b = 0.25f;
  return a * b;  // subnormal unless flushed
}

float subnormal_operand_times_two() {
  volatile float a = FLT_MIN / 4;  // a subnormal constant (not computed under the mode)
  volatile float b = 2.0f;
  return a * b;
}

class FloatEnv : public ::testing::Test {
 protected:
  void SetUp() override { saved_ = _mm_getcsr(); }
  void TearDown() override {
    _mm_setcsr(saved_);
    ::unsetenv("RPR_FLUSH_SUBNORMALS");
  }
  unsigned saved_ = 0;
};

TEST_F(FloatEnv, FlushesSubnormalResultsAndOperands) {
  _mm_setcsr(saved_ & ~0x8040u);
  ASSERT_GT(tiny_product(), 0.0f);  // IEEE gradual underflow first
  ASSERT_FALSE(flushes_subnormals());
  const FloatMode mode = flush_subnormals();
  EXPECT_TRUE(mode.applied) << mode.detail;
  EXPECT_TRUE(flushes_subnormals());
  EXPECT_EQ(tiny_product(), 0.0f);
  EXPECT_EQ(subnormal_operand_times_two(), 0.0f);
  EXPECT_EQ(FLT_MIN * 1.0f, FLT_MIN);  // normal floats are untouched
}

TEST_F(FloatEnv, ThreadsStartedAfterwardsInheritTheMode) {
  flush_subnormals();
  float in_thread = -1.0f;
  bool flushes = false;
  std::thread t([&] {
    in_thread = tiny_product();
    flushes = flushes_subnormals();
  });
  t.join();
  EXPECT_TRUE(flushes);
  EXPECT_EQ(in_thread, 0.0f);
}

TEST_F(FloatEnv, EnvironmentVariableZeroLeavesSubnormals) {
  _mm_setcsr(saved_ & ~0x8040u);
  ::setenv("RPR_FLUSH_SUBNORMALS", "0", 1);
  const FloatMode mode = flush_subnormals();
  EXPECT_FALSE(mode.applied);
  EXPECT_NE(mode.detail.find("RPR_FLUSH_SUBNORMALS=0"), std::string::npos) << mode.detail;
  EXPECT_FALSE(flushes_subnormals());
  EXPECT_GT(tiny_product(), 0.0f);
}

}  // namespace
}  // namespace rpr
#endif
