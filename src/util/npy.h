#pragma once
// NumPy .npy files (format version 1.0) holding a 1-D array of packed structured records,
// e.g. [('anchor', '<u4'), ('score', '<f4')]: numpy.load(path) reads them in one call.

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace rpr {

struct NpyField {
  std::string name;   // field name
  std::string dtype;  // numpy type string, little-endian: "<u4", "<i4", "<f4", "<f8"
};

// The complete header (magic, version, length, padded dict) for `count` records.
std::string npy_header(const std::vector<NpyField>& fields, uint64_t count);

// The descr string numpy writes for these fields: "[('a', '<u4'), ('b', '<f4')]".
std::string npy_descr(const std::vector<NpyField>& fields);

struct NpyHeader {
  std::string descr;  // the 'descr' value as written
  bool fortran_order = false;
  std::vector<uint64_t> shape;  // e.g. {count}
};

// Reads and parses the header; the stream is left at the first data byte. Throws InputError
// naming `path` on a missing magic, an unsupported version or a malformed dict.
NpyHeader read_npy_header(std::istream& in, const std::string& path);

}  // namespace rpr
