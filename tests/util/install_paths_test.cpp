#include "util/install_paths.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "test_util.h"

namespace rpr {
namespace {

namespace fs = std::filesystem;

// A share directory named by RPR_SHARE_DIR, restored afterwards.
class InstallPathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* old = std::getenv("RPR_SHARE_DIR");
    had_old_ = old != nullptr;
    if (had_old_) old_ = old;
    share_ = dir_.file("share");
    fs::create_directories(fs::path(share_) / "configs");
    std::ofstream(fs::path(share_) / "configs" / "shipped.yaml") << "seed: 1\n";
    setenv("RPR_SHARE_DIR", share_.c_str(), 1);
  }
  void TearDown() override {
    if (had_old_) {
      setenv("RPR_SHARE_DIR", old_.c_str(), 1);
    } else {
      unsetenv("RPR_SHARE_DIR");
    }
  }
  test::TempDir dir_;
  std::string share_;
  std::string old_;
  bool had_old_ = false;
};

TEST_F(InstallPathsTest, RelativePathsMissingHereResolveToTheShippedCopy) {
  EXPECT_EQ(share_dir(), share_);
  EXPECT_EQ(fs::path(resolve_shipped_path("configs/shipped.yaml")),
            fs::path(share_) / "configs" / "shipped.yaml");
  // Neither here nor shipped: unchanged, so the reader's error names what the user typed.
  EXPECT_EQ(resolve_shipped_path("configs/none.yaml"), "configs/none.yaml");
  // Absolute and empty paths are never rewritten.
  const std::string absolute = dir_.file("configs/shipped.yaml");
  EXPECT_EQ(resolve_shipped_path(absolute), absolute);
  EXPECT_EQ(resolve_shipped_path(""), "");
}

TEST_F(InstallPathsTest, AFileInTheWorkingDirectoryWins) {
  const fs::path here = fs::current_path();
  fs::create_directories(fs::path(dir_.file("cwd")) / "configs");
  std::ofstream(fs::path(dir_.file("cwd")) / "configs" / "shipped.yaml") << "seed: 2\n";
  fs::current_path(dir_.file("cwd"));
  const std::string resolved = resolve_shipped_path("configs/shipped.yaml");
  fs::current_path(here);
  EXPECT_EQ(resolved, "configs/shipped.yaml");
}

TEST_F(InstallPathsTest, WithoutAShareDirectoryTheSourceTreeServesABuildTree) {
  setenv("RPR_SHARE_DIR", dir_.file("missing").c_str(), 1);
  // A build tree's binary falls back to its source tree, which holds the shipped configs.
  const std::string share = share_dir();
  ASSERT_FALSE(share.empty());
  EXPECT_TRUE(fs::exists(fs::path(share) / "configs" / "quick.yaml")) << share;
}

}  // namespace
}  // namespace rpr
