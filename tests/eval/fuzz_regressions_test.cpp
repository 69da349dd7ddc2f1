// Inputs found by the libFuzzer harnesses (fuzz/, scripts/fuzz.sh) that crashed or exhausted
// memory in a parser of the eval layer, each now refused with one clear InputError naming the
// file. The inputs are rebuilt here from what triggered the bug.
#include <gtest/gtest.h>
#include <zip.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "data/pose_file.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;
using testing::HasSubstr;

// A map-free submission with one stored (uncompressed) member.
std::string write_zip(const std::string& path, const std::string& member, const std::string& text) {
  int error = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  EXPECT_NE(archive, nullptr);
  zip_source_t* source = zip_source_buffer(archive, text.data(), text.size(), 0);
  const zip_int64_t index = zip_file_add(archive, member.c_str(), source, ZIP_FL_OVERWRITE);
  EXPECT_GE(index, 0);
  EXPECT_EQ(zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), ZIP_CM_STORE, 0),
            0);
  EXPECT_EQ(zip_close(archive), 0);
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void put_u32(std::string& bytes, size_t at, uint32_t value) {
  for (int k = 0; k < 4; ++k) bytes[at + k] = static_cast<char>((value >> (8 * k)) & 0xff);
}

// fuzz pose_file: a zip whose member claims 4 GiB (the uncompressed-size fields of the local
// and the central header, 200 bytes of archive in all) was allocated at that size before the
// first read.
TEST(FuzzRegressions, ZipMemberClaimingGigabytes) {
  TempDir dir;
  const std::string path = dir.file("submission.zip");
  std::string bytes = write_zip(path, "pose_s1.txt", "a.png 1 0 0 0 0 0 0\n");
  const size_t local = bytes.find("PK\x03\x04");
  const size_t central = bytes.find("PK\x01\x02");
  ASSERT_NE(local, std::string::npos);
  ASSERT_NE(central, std::string::npos);
  put_u32(bytes, local + 22, 0xfffffff0u);
  put_u32(bytes, central + 24, 0xfffffff0u);
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    read_pose_file(path, std::nullopt, "s1", false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": member pose_s1.txt claims 4294967280 bytes"));
  }
}

// The same archive with a size that is small but wrong reads what is there and says so.
TEST(FuzzRegressions, ZipMemberSizeWrong) {
  TempDir dir;
  const std::string path = dir.file("submission.zip");
  const std::string text = "a.png 1 0 0 0 0 0 0\n";
  std::string bytes = write_zip(path, "pose_s1.txt", text);
  put_u32(bytes, bytes.find("PK\x03\x04") + 22, 4096);
  put_u32(bytes, bytes.find("PK\x01\x02") + 24, 4096);
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    read_pose_file(path, std::nullopt, "s1", false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": member pose_s1.txt is truncated or corrupt"));
  }
}

}  // namespace
}  // namespace rpr
