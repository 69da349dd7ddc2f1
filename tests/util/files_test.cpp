#include "util/files.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"
#include "util/error.h"
#include "util/npy.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace rpr {
namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(AtomicFile, CommitReplacesAndAbortKeepsPrevious) {
  test::TempDir dir;
  const std::string path = dir.file("out.txt");
  write_text_atomic(path, "first");
  EXPECT_EQ(read_all(path), "first");
  {
    AtomicFile file(path);
    file.stream() << "second, interrupted";
    // No commit: as if an exception unwound the writer.
  }
  EXPECT_EQ(read_all(path), "first");
  size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    entries += !e.is_directory();
  EXPECT_EQ(entries, 1u);  // no temporary file left behind
}

TEST(AtomicFile, UnwritableDirectoryIsAClearError) {
  EXPECT_THROW(AtomicFile("/proc/rpr-not-writable/x.txt"), InputError);
}

size_t count_files(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

std::string write_error(const std::string& path, const std::string& text) {
  try {
    write_text_atomic(path, text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, InjectedWriteFailureKeepsThePreviousFile) {
  test::TempDir dir;
  const std::string path = dir.file("result.json");
  write_text_atomic(path, "previous");
  set_write_failure_after_bytes(1000);
  const std::string message = write_error(path, std::string(200000, 'x'));
  set_write_failure_after_bytes(-1);
  EXPECT_EQ(message, path +
                         ": write failed (No space left on device); the previous file, if any, "
                         "is unchanged");
  EXPECT_EQ(read_all(path), "previous");
  EXPECT_EQ(count_files(dir.path()), 1u);  // the temporary file is gone
  write_text_atomic(path, "next");         // the hook is off again
  EXPECT_EQ(read_all(path), "next");
}

TEST(AtomicFile, BudgetIsSharedAcrossFiles) {
  test::TempDir dir;
  set_write_failure_after_bytes(10);
  EXPECT_EQ(write_error(dir.file("a"), "123456"), "");
  EXPECT_NE(write_error(dir.file("b"), "123456").find("No space left on device"),
            std::string::npos);
  set_write_failure_after_bytes(-1);
  EXPECT_EQ(read_all(dir.file("a")), "123456");
  EXPECT_FALSE(std::filesystem::exists(dir.file("b")));
}

// A small tmpfs mounted for the test (root in a container may mount; others skip).
class SmallTmpfs {
 public:
  explicit SmallTmpfs(const std::string& dir, const char* options = "size=256k") : dir_(dir) {
    std::filesystem::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options) == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  bool remount_read_only() {
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, "size=256k") == 0;
  }

 private:
  std::string dir_;
  bool mounted_ = false;
};

TEST(AtomicFile, FullDiskIsAClearErrorAndKeepsThePreviousFile) {
  test::TempDir dir;
  SmallTmpfs disk(dir.file("disk"));
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  const std::string path = dir.file("disk/pairs.npy");
  write_text_atomic(path, "previous result");
  const std::string message = write_error(path, std::string(1 << 20, 'x'));  // 1 MiB > 256 KiB
  EXPECT_EQ(message, path +
                         ": write failed (No space left on device); the previous file, if any, "
                         "is unchanged");
  EXPECT_EQ(read_all(path), "previous result");
  EXPECT_EQ(count_files(dir.file("disk")), 1u);
  EXPECT_EQ(write_error(path, "fits"), "");  // the space of the failed write was given back
  EXPECT_EQ(read_all(path), "fits");
}

TEST(AtomicFile, UnwritableDirectoryKeepsThePreviousFile) {
  test::TempDir dir;
  const std::string sub = dir.file("out");
  std::filesystem::create_directories(sub);
  const std::string path = sub + "/metrics.csv";
  std::string expected;
  if (::geteuid() == 0) {
    // Root ignores permission bits: a read-only mount is unwritable for root too.
    SmallTmpfs disk(sub);
    if (!disk.mounted()) GTEST_SKIP() << "root, and cannot mount a tmpfs";
    write_text_atomic(path, "previous");
    ASSERT_TRUE(disk.remount_read_only());
    const std::string message = write_error(path, "new");
    EXPECT_EQ(message, path + ": cannot open for writing (Read-only file system)");
    EXPECT_EQ(read_all(path), "previous");
    return;
  }
  write_text_atomic(path, "previous");
  ::chmod(sub.c_str(), 0555);
  const std::string message = write_error(path, "new");
  ::chmod(sub.c_str(), 0755);
  EXPECT_EQ(message, path + ": cannot open for writing (Permission denied)");
  EXPECT_EQ(read_all(path), "previous");
}

TEST(RemoveStaleTempFiles, RemovesOnlyThoseOfDeadProcesses) {
  test::TempDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a pid that no longer runs
  const std::string dead = str_cat("a.npy.tmp.", child, ".0");
  const std::string live = str_cat("b.npy.tmp.", ::getpid(), ".3");
  test::write_file(dir.file(dead), "partial");
  test::write_file(dir.file("sub/" + dead), "partial");
  test::write_file(dir.file(live), "being written");
  test::write_file(dir.file("notes.tmp.txt"), "a user's file");
  test::write_file(dir.file("c.tmp.12x.0"), "not ours");
  EXPECT_EQ(remove_stale_temp_files(dir.path()), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir.file(dead)));
  EXPECT_FALSE(std::filesystem::exists(dir.file("sub/" + dead)));
  EXPECT_TRUE(std::filesystem::exists(dir.file(live)));
  EXPECT_TRUE(std::filesystem::exists(dir.file("notes.tmp.txt")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("c.tmp.12x.0")));
}

TEST(Npy, HeaderIsAlignedAndParsesBack) {
  const std::vector<NpyField> fields = {{"a", "<u4"}, {"b", "<f4"}};
  const std::string header = npy_header(fields, 7);
  EXPECT_EQ(header.size() % 64, 0u);
  std::istringstream in(header);
  const NpyHeader parsed = read_npy_header(in, "x.npy");
  EXPECT_EQ(parsed.descr, "[('a', '<u4'), ('b', '<f4')]");
  ASSERT_EQ(parsed.shape.size(), 1u);
  EXPECT_EQ(parsed.shape[0], 7u);
  EXPECT_FALSE(parsed.fortran_order);
}

TEST(ParallelFor, CoversEveryIndexOnceAndPropagatesErrors) {
  std::vector<int> hits(1000, 0);
  parallel_for(hits.size(), 2, 7, [&](size_t b, size_t e, int) {
    for (size_t i = b; i < e; ++i) ++hits[i];
  });
  for (int h : hits) EXPECT_EQ(h, 1);
  EXPECT_THROW(parallel_for(100, 2, 1,
                            [](size_t b, size_t, int) {
                              if (b == 50) throw InputError("boom");
                            }),
               InputError);
}

TEST(Progress, PlainLinesWhenNotATerminal) {
  test::TempDir dir;
  std::FILE* out = std::fopen(dir.file("log.txt").c_str(), "w");
  {
    Progress progress("work", 100, true, out);
    for (int i = 0; i < 100; ++i) {
      if (i == 45) progress.set_note("loss 0.25");
      progress.add();
    }
  }
  std::fclose(out);
  const std::string log = read_all(dir.file("log.txt"));
  EXPECT_NE(log.find("work: 40% (40/100), 0"), std::string::npos) << log;  // no note yet
  EXPECT_NE(log.find("work: 50% (50/100), loss 0.25, "), std::string::npos) << log;
  EXPECT_NE(log.find("done in"), std::string::npos) << log;
  EXPECT_EQ(log.find('\r'), std::string::npos);
  EXPECT_EQ(Progress::format_duration(125), "2m05s");
}

TEST(ReadFile, WholeFileOrAnErrorNamingIt) {
  test::TempDir dir;
  const std::string bytes("a\0b\r\nlast", 10);
  test::write_file(dir.file("x.bin"), bytes);
  EXPECT_EQ(read_file(dir.file("x.bin")), bytes);
  test::write_file(dir.file("empty"), "");
  EXPECT_EQ(read_file(dir.file("empty")), "");
  // Missing and unreadable (a directory) are errors that name the file, never "".
  for (const std::string& path : {dir.file("missing.json"), dir.path()}) {
    try {
      read_file(path);
      ADD_FAILURE() << path << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(NormalisePath, DotsAndTrailingSlashesGo) {
  EXPECT_EQ(normalise_path("runs/x/"), "runs/x");
  EXPECT_EQ(normalise_path("runs/./x"), "runs/x");
  EXPECT_EQ(normalise_path("runs/y/../x//"), "runs/x");
  EXPECT_EQ(normalise_path("/"), "/");
  EXPECT_EQ(normalise_path(""), ".");
  EXPECT_EQ(normalise_path("./"), ".");
  EXPECT_EQ(normalise_path("/a/b/"), "/a/b");
}

TEST(Npy, RecordWriterWritesHeaderAndRecordsAndChecksTheCount) {
  test::TempDir dir;
  const std::vector<NpyField> fields = {{"a", "<u4"}, {"b", "<f8"}, {"c", "<u1"}};
  EXPECT_EQ(npy_record_size(fields), 13u);
  char records[26];
  for (int i = 0; i < 26; ++i) records[i] = static_cast<char>(i);
  {
    NpyRecordWriter writer(dir.file("ok.npy"), fields, 2);
    writer.write(records, 10);
    writer.write(records + 10, 16);
    writer.commit();
  }
  EXPECT_EQ(read_all(dir.file("ok.npy")), npy_header(fields, 2) + std::string(records, 26));
  // One record short of the header's count: refused, nothing written.
  {
    NpyRecordWriter writer(dir.file("short.npy"), fields, 2);
    writer.write(records, 13);
    EXPECT_THROW(writer.commit(), std::logic_error);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("short.npy")));
}

}  // namespace
}  // namespace rpr
