#pragma once
// NumPy .npy files (format version 1.0) holding a 1-D array of packed structured records,
// e.g. [('anchor', '<u4'), ('score', '<f4')]: numpy.load(path) reads them in one call.

#include <cstdint>
#include <istream>
#include <memory>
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

// The bytes of one packed record: the sum of the fields' sizes (the digits of "<u4", "<f8", ...).
size_t npy_record_size(const std::vector<NpyField>& fields);

class AtomicFile;

// Writes a .npy file of `count` packed records atomically (util/files.h AtomicFile): the header
// at construction, the records through write(), in order, then commit(), which checks that
// exactly count * npy_record_size(fields) bytes came and renames the file into place. Without
// commit() (an exception) the target is left as it was. The one way records become a .npy file.
class NpyRecordWriter {
 public:
  NpyRecordWriter(const std::string& path, const std::vector<NpyField>& fields, uint64_t count);
  ~NpyRecordWriter();
  NpyRecordWriter(const NpyRecordWriter&) = delete;
  NpyRecordWriter& operator=(const NpyRecordWriter&) = delete;

  // The next `bytes` bytes of records (any whole or partial number of records).
  void write(const void* records, size_t bytes);
  // Throws std::logic_error when the byte count differs from the header's (a programming error),
  // InputError naming the file when the write fails.
  void commit();

 private:
  std::unique_ptr<AtomicFile> file_;
  uint64_t expected_bytes_ = 0;
  uint64_t written_bytes_ = 0;
};

struct NpyHeader {
  std::string descr;  // the 'descr' value as written
  bool fortran_order = false;
  std::vector<uint64_t> shape;  // e.g. {count}
};

// Reads and parses the header; the stream is left at the first data byte. Throws InputError
// naming `path` on a missing magic, an unsupported version or a malformed dict.
NpyHeader read_npy_header(std::istream& in, const std::string& path);

}  // namespace rpr
