#include "util/files.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rpr
