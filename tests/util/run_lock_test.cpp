// util/run_lock.h: output locks across processes (fork), stale locks of dead processes, the
// release on SIGKILL and mutual exclusion under contention.
#include "util/run_lock.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

namespace fs = std::filesystem;

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A child process that takes the lock of `dir`, reports through a pipe and then waits for the
// parent to close its end (or for SIGKILL).
class LockingChild {
 public:
  explicit LockingChild(const std::string& dir) {
    int ready[2];
    int release[2];
    if (::pipe(ready) != 0 || ::pipe(release) != 0) throw std::runtime_error("pipe failed");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(ready[0]);
      ::close(release[1]);
      char status = 'x';
      try {
        OutputLock lock = OutputLock::directory(dir, "rpr test");
        status = 'y';
        (void)!::write(ready[1], &status, 1);
        char c;
        (void)!::read(release[0], &c, 1);  // returns when the parent closes its end
        lock.release();
      } catch (...) {
        (void)!::write(ready[1], &status, 1);
      }
      ::_exit(0);
    }
    ::close(ready[1]);
    ::close(release[0]);
    release_fd_ = release[1];
    char status = 'x';
    locked_ = ::read(ready[0], &status, 1) == 1 && status == 'y';
    ::close(ready[0]);
  }
  ~LockingChild() {
    finish();
    if (pid_ > 0) ::waitpid(pid_, nullptr, 0);
  }
  pid_t pid() const { return pid_; }
  bool locked() const { return locked_; }
  // Lets the child release the lock and exit normally.
  void finish() {
    if (release_fd_ >= 0) ::close(release_fd_);
    release_fd_ = -1;
    if (pid_ > 0) ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  void kill() {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  int release_fd_ = -1;
  bool locked_ = false;
};

std::string refusal(const std::string& dir) {
  try {
    OutputLock lock = OutputLock::directory(dir, "rpr second");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputLock, SecondLockInAnotherProcessIsRefusedWithTheHoldersPid) {
  test::TempDir tmp;
  const std::string dir = tmp.file("run");
  LockingChild child(dir);
  ASSERT_TRUE(child.locked());
  const std::string message = refusal(dir);
  EXPECT_NE(
      message.find(dir + " is in use by `rpr test` (PID " + std::to_string(child.pid()) + " on "),
      std::string::npos)
      << message;
  EXPECT_NE(message.find(", since 20"), std::string::npos) << message;
  EXPECT_NE(message.find("wait for it to finish or choose another --out"), std::string::npos);
  const LockHolder holder = LockHolder::parse(read_all(fs::path(dir) / kLockFileName));
  EXPECT_EQ(holder.pid, child.pid());
  EXPECT_EQ(holder.command, "rpr test");

  child.finish();  // a normal release removes the lock file
  EXPECT_FALSE(fs::exists(fs::path(dir) / kLockFileName));
  OutputLock lock = OutputLock::directory(dir, "rpr third");
  EXPECT_TRUE(lock.held());
  EXPECT_FALSE(lock.stale().has_value());
}

TEST(OutputLock, LockIsFreedWhenTheHolderIsKilledAndItsFileTakenOver) {
  test::TempDir tmp;
  const std::string dir = tmp.file("run");
  LockingChild child(dir);
  ASSERT_TRUE(child.locked());
  const pid_t dead = child.pid();
  EXPECT_NE(refusal(dir), "");
  child.kill();
  EXPECT_TRUE(fs::exists(fs::path(dir) / kLockFileName));  // left behind by kill -9
  OutputLock lock = OutputLock::directory(dir, "rpr after");
  ASSERT_TRUE(lock.stale().has_value());
  EXPECT_EQ(lock.stale()->pid, dead);
  EXPECT_EQ(lock.stale()->command, "rpr test");
  const LockHolder now = LockHolder::parse(read_all(lock.lock_file()));
  EXPECT_EQ(now.pid, ::getpid());
  EXPECT_EQ(now.command, "rpr after");
}

TEST(OutputLock, StaleLockFileOfADeadProcessIsTakenOver) {
  test::TempDir tmp;
  const std::string dir = tmp.file("run");
  fs::create_directories(dir);
  test::write_file(dir + "/" + kLockFileName,
                   "pid: 999999\nhost: elsewhere\nsince: 2020-01-01 00:00:00\ncommand: rpr "
                   "train\n");
  OutputLock lock = OutputLock::directory(dir, "rpr eval");
  ASSERT_TRUE(lock.stale().has_value());
  EXPECT_EQ(lock.stale()->describe(),
            "`rpr train` (PID 999999 on elsewhere, since 2020-01-01 00:00:00)");
  lock.release();
  EXPECT_FALSE(fs::exists(fs::path(dir) / kLockFileName));
  EXPECT_TRUE(fs::is_directory(dir));  // it existed before: kept
}

TEST(OutputLock, SameProcessSecondLockIsRefusedToo) {
  test::TempDir tmp;
  OutputLock first = OutputLock::directory(tmp.file("run/"), "rpr one");
  EXPECT_NE(refusal(tmp.file("run")).find("is in use by `rpr one` (PID"), std::string::npos);
  OutputLock moved = std::move(first);
  EXPECT_TRUE(moved.held());
  EXPECT_FALSE(first.held());  // NOLINT(bugprone-use-after-move): moved-from state is defined
  EXPECT_NE(refusal(tmp.file("run")), "");
}

TEST(OutputLock, DirectoriesItCreatedAreRemovedIfStillEmpty) {
  test::TempDir tmp;
  {
    OutputLock lock = OutputLock::directory(tmp.file("a/b/c"), "rpr x");
    EXPECT_TRUE(fs::is_directory(tmp.file("a/b/c")));
  }
  EXPECT_FALSE(fs::exists(tmp.file("a")));  // nothing left by a command that wrote nothing
  {
    OutputLock lock = OutputLock::directory(tmp.file("a/b/c"), "rpr x");
    test::write_file(tmp.file("a/b/c/result.txt"), "ok");
  }
  EXPECT_TRUE(fs::exists(tmp.file("a/b/c/result.txt")));
  EXPECT_FALSE(fs::exists(tmp.file("a/b/c/.rpr.lock")));
}

TEST(OutputLock, BesideLocksAFileNextToThePath) {
  test::TempDir tmp;
  OutputLock lock = OutputLock::beside(tmp.file("scenes/room/"), "rpr synth");
  EXPECT_EQ(lock.lock_file(), tmp.file("scenes/room.lock"));
  EXPECT_TRUE(fs::exists(tmp.file("scenes/room.lock")));
  EXPECT_FALSE(fs::exists(tmp.file("scenes/room")));  // the output itself is not created
  try {
    OutputLock second = OutputLock::beside(tmp.file("scenes/room"), "rpr synth");
    ADD_FAILURE() << "second lock granted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(tmp.file("scenes/room") + " is in use by `rpr synth`"),
              std::string::npos)
        << e.what();
  }
  lock.release();
  EXPECT_FALSE(fs::exists(tmp.file("scenes")));
}

// Processes that take and release the lock in a loop: at most one at a time may hold it, also
// while holders remove the lock file on release.
TEST(OutputLock, MutualExclusionUnderContention) {
  test::TempDir tmp;
  const std::string dir = tmp.file("run");
  fs::create_directories(dir);
  const std::string marker = tmp.file("run/holder");
  constexpr int kChildren = 4;
  constexpr int kRounds = 300;
  std::vector<pid_t> children;
  for (int c = 0; c < kChildren; ++c) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      int held = 0;
      for (int attempt = 0; attempt < 100000 && held < kRounds; ++attempt) {
        try {
          OutputLock lock = OutputLock::directory(dir, "rpr contender");
          const int fd = ::open(marker.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
          if (fd < 0) ::_exit(2);  // someone else holds it too
          ::close(fd);
          ::unlink(marker.c_str());
          ++held;
        } catch (const InputError&) {
        }
      }
      ::_exit(held == kRounds ? 0 : 3);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "2: two holders at once; 3: starved";
  }
  EXPECT_FALSE(fs::exists(fs::path(dir) / kLockFileName));
}

TEST(LockHolder, TextRoundTripAndDescription) {
  LockHolder h;
  h.pid = 42;
  h.host = "node1";
  h.since = "2024-05-01 12:00:01";
  h.command = "rpr train";
  const LockHolder back = LockHolder::parse(h.to_text());
  EXPECT_EQ(back.pid, 42);
  EXPECT_EQ(back.host, "node1");
  EXPECT_EQ(back.since, h.since);
  EXPECT_EQ(back.command, "rpr train");
  EXPECT_EQ(h.describe(), "`rpr train` (PID 42 on node1, since 2024-05-01 12:00:01)");
  EXPECT_EQ(LockHolder::parse("").describe(), "another rpr process");
}

}  // namespace
}  // namespace rpr
