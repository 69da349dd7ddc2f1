// Output locks end to end (app/cli.h lock_output_dir): a command whose --out is held by another
// live process is refused with the holder's PID and writes nothing; once the holder is killed,
// the next command takes the stale lock over and runs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "run_command.h"
#include "test_util.h"
#include "util/run_lock.h"

namespace rpr {
namespace {

namespace fs = std::filesystem;

// A child process holding a lock (directory or beside) until it is killed.
class Holder {
 public:
  Holder(const std::string& path, bool beside) {
    int ready[2];
    if (::pipe(ready) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(ready[0]);
      char status = 'x';
      try {
        OutputLock lock = beside ? OutputLock::beside(path, "rpr train")
                                 : OutputLock::directory(path, "rpr train");
        status = 'y';
        (void)!::write(ready[1], &status, 1);
        for (;;) ::pause();
      } catch (...) {
        (void)!::write(ready[1], &status, 1);
      }
      ::_exit(1);
    }
    ::close(ready[1]);
    char status = 'x';
    locked_ = ::read(ready[0], &status, 1) == 1 && status == 'y';
    ::close(ready[0]);
  }
  ~Holder() { kill(); }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  pid_t pid() const { return pid_; }
  bool locked() const { return locked_; }

 private:
  pid_t pid_ = -1;
  bool locked_ = false;
};

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(OutputLockCommand, PairsOnABusyOutIsRefusedThenTakesTheStaleLockOver) {
  test::TempDir dir;
  const std::string scene = dir.file("scene");
  const test::CommandResult made = test::run_command(
      synth_main, "synth",
      {"--config", test::source_dir() + "/configs/synth_small.yaml", "--out", scene, "--quiet",
       "--set", "synth.shadows=false", "--set", "synth.frames_per_sequence=8"});
  ASSERT_EQ(made.code, kExitOk) << made.err;

  const std::string out = dir.file("pairs");
  const std::vector<std::string> args = {"--set", "dataset.root=" + scene, "--out", out, "-q"};
  Holder holder(out, false);
  ASSERT_TRUE(holder.locked());
  const test::CommandResult refused = test::run_command(pairs_main, "pairs", args);
  EXPECT_EQ(refused.code, kExitInputError);
  EXPECT_NE(refused.err.find("error: " + out + " is in use by `rpr train` (PID " +
                             std::to_string(holder.pid()) + " on "),
            std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("wait for it to finish or choose another --out"), std::string::npos);
  EXPECT_EQ(names_in(out), std::vector<std::string>{".rpr.lock"});  // nothing written

  const pid_t dead = holder.pid();
  holder.kill();  // kill -9: the lock file stays, its flock goes
  const test::CommandResult ran =
      test::run_command(pairs_main, "pairs", {"--set", "dataset.root=" + scene, "--out", out});
  ASSERT_EQ(ran.code, kExitOk) << ran.err;
  EXPECT_NE(ran.err.find("took over the lock left by `rpr train` (PID " + std::to_string(dead)),
            std::string::npos)
      << ran.err;
  EXPECT_TRUE(fs::exists(out + "/pairs_train_train.npy"));
  EXPECT_FALSE(fs::exists(out + "/.rpr.lock"));  // removed on a normal exit
}

TEST(OutputLockCommand, SynthOnABusyOutIsRefusedBeforeRendering) {
  test::TempDir dir;
  const std::string out = dir.file("scene");
  Holder holder(out, true);
  ASSERT_TRUE(holder.locked());
  const test::CommandResult refused = test::run_command(
      synth_main, "synth",
      {"--config", test::source_dir() + "/configs/synth_small.yaml", "--out", out, "-q"});
  EXPECT_EQ(refused.code, kExitInputError);
  EXPECT_NE(
      refused.err.find(out + " is in use by `rpr train` (PID " + std::to_string(holder.pid())),
      std::string::npos)
      << refused.err;
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"scene.lock"});  // no .incomplete
}

}  // namespace
}  // namespace rpr
