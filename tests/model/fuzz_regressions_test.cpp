// Inputs found by the libFuzzer harness fuzz/checkpoint_fuzzer.cpp (scripts/fuzz.sh,
// RPR_FUZZ_TORCH=1) that escaped checkpoint loading as something other than an InputError.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "model/model.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;
using testing::HasSubstr;

// fuzz checkpoint: one byte changed in data.pkl ("torch._utils" -> "torch._$tils", the stored
// zip has no CRC check on load) made torch's type parser throw std::runtime_error ("expected a
// valid token but found '$'"), which open_archive did not catch (only c10::Error).
TEST(FuzzRegressions, CheckpointWithACorruptPickle) {
  TempDir dir;
  const std::string path = dir.file("naive.pt");
  ModelOptions options;
  options.type = ModelType::kNaive;
  save_model(path, build_model(options));
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const size_t at = bytes.find("torch._utils");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 7] = '$';
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    load_model(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": not a readable torch archive ("));
    EXPECT_THAT(e.what(), HasSubstr("'$'"));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rpr
