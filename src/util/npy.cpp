#include "util/npy.h"

#include <cctype>
#include <cstring>

#include "util/error.h"
#include "util/files.h"

namespace rpr {

std::string npy_descr(const std::vector<NpyField>& fields) {
  std::string descr = "[";
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) descr += ", ";
    descr += "('" + fields[i].name + "', '" + fields[i].dtype + "')";
  }
  descr += "]";
  return descr;
}

std::string npy_header(const std::vector<NpyField>& fields, uint64_t count) {
  std::string dict = "{'descr': " + npy_descr(fields) + ", 'fortran_order': False, 'shape': (" +
                     std::to_string(count) + ",), }";
  // magic (6) + version (2) + length (2) + dict + '\n' must be a multiple of 64.
  const size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string header("\x93NUMPY\x01\x00", 8);
  const uint16_t length = static_cast<uint16_t>(dict.size());
  header += static_cast<char>(length & 0xff);
  header += static_cast<char>(length >> 8);
  return header + dict;
}

size_t npy_record_size(const std::vector<NpyField>& fields) {
  size_t bytes = 0;
  for (const NpyField& field : fields) {
    const size_t digits = field.dtype.find_first_of("0123456789");
    if (digits == std::string::npos) {
      throw std::logic_error(
          str_cat("npy field '", field.name, "': dtype '", field.dtype, "' has no size"));
    }
    bytes += std::stoul(field.dtype.substr(digits));
  }
  return bytes;
}

NpyRecordWriter::NpyRecordWriter(const std::string& path, const std::vector<NpyField>& fields,
                                 uint64_t count)
    : file_(std::make_unique<AtomicFile>(path)), expected_bytes_(count * npy_record_size(fields)) {
  const std::string header = npy_header(fields, count);
  file_->stream().write(header.data(), static_cast<std::streamsize>(header.size()));
}

NpyRecordWriter::~NpyRecordWriter() = default;

void NpyRecordWriter::write(const void* records, size_t bytes) {
  file_->stream().write(static_cast<const char*>(records), static_cast<std::streamsize>(bytes));
  written_bytes_ += bytes;
}

void NpyRecordWriter::commit() {
  if (written_bytes_ != expected_bytes_) {
    throw std::logic_error(str_cat(file_->path(), ": ", written_bytes_,
                                   " bytes of records written, the header announces ",
                                   expected_bytes_));
  }
  file_->commit();
}

namespace {

// Returns the text after "'key':" up to the matching end of its value.
std::string dict_value(const std::string& dict, const std::string& key, const std::string& path) {
  const std::string needle = "'" + key + "':";
  const size_t pos = dict.find(needle);
  if (pos == std::string::npos) {
    throw InputError(str_cat(path, ": npy header has no '", key, "' entry"));
  }
  size_t start = pos + needle.size();
  while (start < dict.size() && dict[start] == ' ') ++start;
  int depth = 0;
  bool quoted = false;
  size_t end = start;
  for (; end < dict.size(); ++end) {
    const char c = dict[end];
    if (c == '\'') quoted = !quoted;
    if (quoted) continue;
    if (c == '[' || c == '(' || c == '{') ++depth;
    if (c == ']' || c == ')' || c == '}') {
      if (depth == 0) break;
      --depth;
    }
    if (c == ',' && depth == 0) break;
  }
  return dict.substr(start, end - start);
}

}  // namespace

NpyHeader read_npy_header(std::istream& in, const std::string& path) {
  char prefix[10];
  if (!in.read(prefix, 10) || std::memcmp(prefix, "\x93NUMPY", 6) != 0) {
    throw InputError(str_cat(path, ": not a .npy file (missing the \\x93NUMPY magic)"));
  }
  const int major = static_cast<unsigned char>(prefix[6]);
  uint32_t length = 0;
  if (major == 1) {
    length = static_cast<unsigned char>(prefix[8]) | (static_cast<unsigned char>(prefix[9]) << 8);
  } else if (major == 2 || major == 3) {
    char extra[2];
    if (!in.read(extra, 2)) throw InputError(str_cat(path, ": truncated .npy header"));
    length = static_cast<unsigned char>(prefix[8]) | (static_cast<unsigned char>(prefix[9]) << 8) |
             (static_cast<uint32_t>(static_cast<unsigned char>(extra[0])) << 16) |
             (static_cast<uint32_t>(static_cast<unsigned char>(extra[1])) << 24);
  } else {
    throw InputError(str_cat(path, ": unsupported .npy version ", major));
  }
  // numpy writes headers of a few hundred bytes (and numpy.load refuses more than 10000 by
  // default); a larger length is corruption, not a reason to allocate up to 4 GiB.
  constexpr uint32_t kMaxHeaderBytes = 1 << 20;
  if (length > kMaxHeaderBytes) {
    throw InputError(str_cat(path, ": .npy header length ", length,
                             " bytes is implausible (at most ", kMaxHeaderBytes,
                             " expected; a corrupt file?)"));
  }
  std::string dict(length, '\0');
  if (!in.read(dict.data(), length)) throw InputError(str_cat(path, ": truncated .npy header"));
  NpyHeader header;
  header.descr = dict_value(dict, "descr", path);
  header.fortran_order = dict_value(dict, "fortran_order", path) == "True";
  const std::string shape = dict_value(dict, "shape", path);
  size_t i = 0;
  while (i < shape.size()) {
    if (std::isdigit(static_cast<unsigned char>(shape[i]))) {
      size_t j = i;
      while (j < shape.size() && std::isdigit(static_cast<unsigned char>(shape[j]))) ++j;
      uint64_t value = 0;
      for (size_t k = i; k < j; ++k) {
        const uint64_t digit = static_cast<uint64_t>(shape[k] - '0');
        if (value > (UINT64_MAX - digit) / 10) {
          throw InputError(str_cat(path, ": npy header shape ", shape.substr(i, j - i),
                                   " does not fit in 64 bits"));
        }
        value = 10 * value + digit;
      }
      header.shape.push_back(value);
      i = j;
    } else {
      ++i;
    }
  }
  return header;
}

}  // namespace rpr
