// Test main: every test starts from the same random state (std::rand and the project's
// test RNG), so a failure reproduces.
#include <gtest/gtest.h>

#include <cstdlib>

#include "test_util.h"

namespace {

class SeedListener : public ::testing::EmptyTestEventListener {
  void OnTestStart(const ::testing::TestInfo&) override {
    std::srand(12345);
    rpr::test::rng().seed(12345);
  }
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new SeedListener);
  return RUN_ALL_TESTS();
}
