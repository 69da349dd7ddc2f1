// Inputs found by the libFuzzer harnesses (fuzz/, scripts/fuzz.sh) that crashed, hung or
// exhausted memory in a parser of the util and data layers, each now refused with one clear
// InputError naming the file. The inputs are reduced by hand to what triggered the bug.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "data/image.h"
#include "data/pair_file.h"
#include "test_util.h"
#include "util/error.h"
#include "util/npy.h"

namespace rpr {
namespace {

using test::TempDir;
using test::write_file;
using testing::HasSubstr;

std::string npy_error(const std::string& bytes) {
  std::istringstream in(bytes);
  try {
    read_npy_header(in, "pairs.npy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A version 1.0 header holding `dict` (length in two little-endian bytes).
std::string npy_v1(const std::string& dict) {
  std::string bytes("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(dict.size() & 0xff);
  bytes += static_cast<char>(dict.size() >> 8);
  return bytes + dict;
}

// fuzz npy: a shape beyond 64 bits made std::stoull throw std::out_of_range.
TEST(FuzzRegressions, NpyShapeBeyond64Bits) {
  const std::string error = npy_error(
      npy_v1("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999999,), }\n"));
  EXPECT_THAT(error, HasSubstr("pairs.npy: npy header shape 99999999999999999999999"));
  EXPECT_THAT(error, HasSubstr("does not fit in 64 bits"));
  // The largest 64-bit value still parses.
  std::istringstream in(
      npy_v1("{'descr': '<f4', 'fortran_order': False, 'shape': (18446744073709551615,), }\n"));
  EXPECT_EQ(read_npy_header(in, "pairs.npy").shape.at(0), 18446744073709551615ull);
}

// fuzz npy: a version 2.0 header length of ~4 GiB in a 12-byte file was allocated before the
// read failed.
TEST(FuzzRegressions, NpyHeaderLengthImplausible) {
  const std::string error = npy_error(std::string("\x93NUMPY\x02\x00\xf0\xff\xff\xff", 12));
  EXPECT_THAT(error, HasSubstr("pairs.npy: .npy header length 4294967280 bytes is implausible"));
}

// fuzz image: 128 bytes then "DICM" went to OpenCV's DICOM decoder, where GDCM's reader failed
// an assert (abort). Only PNG and JPEG reach OpenCV now.
TEST(FuzzRegressions, ImageWithDicomSignature) {
  TempDir dir;
  const std::string path = dir.file("frame.png");
  write_file(path, std::string("\x89PNG\r\n\x1a", 7) + std::string(121, '\0') + "DICMIEN");
  for (int reader = 0; reader < 2; ++reader) {
    try {
      if (reader == 0) read_image_rgb(path);
      if (reader == 1) read_image_size(path);
      FAIL() << "reader " << reader;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path + ": not a PNG or JPEG image (DICOM)"));
    }
  }
}

// fuzz pair_file: a sidecar and an .npy header agreeing on 10^15 pairs in a file of 6 records
// resized the record vector (40 PB) before reading.
TEST(FuzzRegressions, PairFileCountBeyondTheData) {
  TempDir dir;
  PairSet set;
  set.info.scene = "s";
  set.info.format = "pose_list";
  set.info.anchor_split = set.info.query_split = "train";
  set.info.anchor_names = set.info.query_names = {"a", "b"};
  set.pairs.resize(6);
  const std::string npy = dir.file("pairs.npy");
  write_pair_set(npy, set);

  const uint64_t claimed = 1000000000000000ull;
  std::ifstream in(npy, std::ios::binary);
  read_npy_header(in, npy);
  const std::string records((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<NpyField> fields = {
      {"anchor", "<u4"}, {"query", "<u4"}, {"score", "<f4"}, {"qw", "<f4"}, {"qx", "<f4"},
      {"qy", "<f4"},     {"qz", "<f4"},    {"tx", "<f4"},    {"ty", "<f4"}, {"tz", "<f4"}};
  write_file(npy, npy_header(fields, claimed) + records);
  nlohmann::json sidecar = nlohmann::json::parse(std::ifstream(pair_sidecar_path(npy)));
  sidecar["count"] = claimed;
  write_file(pair_sidecar_path(npy), sidecar.dump());

  try {
    read_pair_set(npy);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(npy + ": truncated (expected 1000000000000000 records of 40 "
                                          "bytes, the file holds 240 bytes of data)"));
  }
}

}  // namespace
}  // namespace rpr
