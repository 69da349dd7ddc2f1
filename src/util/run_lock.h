#pragma once
// Output locks: one rpr process at a time writes an output directory. The lock is a small file
// held with flock(2): the kernel releases it when the holder exits in any way (kill -9
// included), so a lock can never outlive its process. The file names the holder in four
// "key: value" lines (LockHolder::to_text), which a refused command quotes:
//   pid: 1234
//   host: node1
//   since: 2024-05-01 12:00:01
//   command: rpr train
// A holder removes the file when it releases the lock (normal exit or an exception); a
// killed holder leaves it behind, and the next command finds its flock free, takes it over and
// reports the dead holder (OutputLock::stale()).
//
// The lock is advisory and local: it keeps rpr processes of one machine (and of a shared
// filesystem whose flock is coherent across hosts) apart, not other programs.

#include <optional>
#include <string>

namespace rpr {

// The lock file inside a locked directory ("<dir>/.rpr.lock").
inline constexpr const char* kLockFileName = ".rpr.lock";

// Who holds (or held) a lock, parsed from the lock file.
struct LockHolder {
  long pid = 0;         // process id
  std::string host;     // hostname
  std::string since;    // local time the lock was taken, "YYYY-MM-DD HH:MM:SS"
  std::string command;  // e.g. "rpr train"

  // "`rpr train` (PID 1234 on node1, since 2024-05-01 12:00:01)".
  std::string describe() const;
  // The file format above, and back (fields missing from `text` stay empty / 0).
  std::string to_text() const;
  static LockHolder parse(const std::string& text);
};

// An exclusive lock held for the object's lifetime; movable, not copyable.
class OutputLock {
 public:
  OutputLock() = default;  // holds nothing
  ~OutputLock();
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  // Locks `dir` for `command` through "<dir>/.rpr.lock", creating dir (and its parents) first;
  // directories it created are removed again on release if they are still empty, so a command
  // that fails early leaves nothing behind. When another live process holds the lock, throws
  // InputError: "<dir> is in use by `rpr train` (PID 1234 on node1, since ...); wait for it to
  // finish or choose another --out".
  static OutputLock directory(const std::string& dir, const std::string& command);

  // Locks `path` through "<path>.lock" beside it (creating the parent directory), for outputs
  // that appear by renaming a finished temporary directory onto `path` (rpr synth), where a file
  // inside would move with the rename. Refusal as for directory().
  static OutputLock beside(const std::string& path, const std::string& command);

  bool held() const { return fd_ >= 0; }
  const std::string& lock_file() const { return lock_file_; }
  // The holder whose lock file was taken over (it died without releasing), if any.
  const std::optional<LockHolder>& stale() const { return stale_; }

  // Removes the lock file and releases the lock (the destructor does this).
  void release();

 private:
  static OutputLock acquire(const std::string& lock_file, const std::string& what,
                            const std::string& command, const std::string& created_dir,
                            const std::string& stop_dir);

  int fd_ = -1;
  std::string lock_file_;
  std::string created_dir_;  // the deepest directory we created (removed on release if empty)
  std::string stop_dir_;     // the existing ancestor up to which created directories are removed
  std::optional<LockHolder> stale_;
};

}  // namespace rpr
