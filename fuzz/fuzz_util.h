#pragma once
// Shared by the libFuzzer harnesses (fuzz/*_fuzzer.cpp, scripts/fuzz.sh). A harness feeds one
// input to a real rpr parser. rpr's own errors (InputError, ConfigError: a clear message naming
// the file, line or key) are the expected outcome of bad input and are swallowed here; any other
// exception escapes LLVMFuzzerTestOneInput, std::terminate aborts, and libFuzzer records the
// input as a crash, as it does for a sanitizer report, a timeout or running out of memory.

#include <cstddef>
#include <cstdint>
#include <string>

namespace rpr::fuzz {

// A directory of this process alone (created on first use under $TMPDIR or /tmp, removed at
// exit), so that harnesses running side by side do not share files.
const std::string& temp_dir();

// Writes `size` bytes to temp_dir()/name (replacing it) and returns the path.
std::string write_temp(const std::string& name, const uint8_t* data, size_t size);
std::string write_temp(const std::string& name, const std::string& text);

// Runs `parse`, swallowing rpr's expected errors.
template <typename Parse>
void expect_clear_errors(Parse&& parse);

}  // namespace rpr::fuzz

#include "util/error.h"

template <typename Parse>
void rpr::fuzz::expect_clear_errors(Parse&& parse) {
  try {
    parse();
  } catch (const rpr::InputError&) {
  } catch (const rpr::ConfigError&) {
  }
}
