#pragma once
// Configuration: a YAML file plus "--set key.path=value" overrides, read key by key onto the
// components' option structs. Every key is declared once, in config/config_keys.cpp; one file can
// hold every command's sections (each command reads its own and accepts the others), while a
// key that no command declares, or a value of the wrong type in any section, is an error naming
// the key path and line. Every key a command reads is recorded with its resolved value
// (defaults included), so a run can write the complete configuration it ran with. yaml-cpp
// stays inside config.cpp.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rpr {

class Config {
 public:
  // Loads `path` (empty: start from an empty configuration, i.e. all defaults) and applies the
  // overrides, each "a.b.c=value" with value parsed as a YAML scalar or flow sequence.
  // Throws ConfigError naming the file (and line) or the override.
  static Config load(const std::string& path, const std::vector<std::string>& overrides = {});
  // From YAML text (tests, embedded defaults).
  static Config from_text(const std::string& yaml, const std::string& source = "<text>");

  Config();
  ~Config();
  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;

  // Each read_* leaves *value unchanged when the key is absent (the default), records the
  // resolved value, and throws ConfigError "<source>: key 'a.b': expected <type>, got '<text>'"
  // on a type mismatch.
  void read(const std::string& key, double* value);
  void read(const std::string& key, int* value);
  void read(const std::string& key, bool* value);
  void read(const std::string& key, std::string* value);
  void read(const std::string& key, std::vector<double>* value);
  void read(const std::string& key, std::vector<std::string>* value);

  bool has(const std::string& key) const;
  // The number of elements of the list at `key` (0 when absent); ConfigError when it is not a
  // list. Elements are read as "key.<index>.<name>" ("datasets.1.root").
  size_t list_size(const std::string& key) const;
  // The names of the keys directly below `section` in the file and overrides ("chess" for
  // generalize.checkpoints.chess), in file order; empty when the section is absent.
  std::vector<std::string> children(const std::string& section) const;
  // Records a value that was derived rather than read (it appears in the resolved config).
  void record(const std::string& key, const std::string& value);

  // Throws ConfigError naming every key in the file (and --set) that config/config_keys.cpp does
  // not declare, with the closest declared key, or whose value is not of its declared type. Keys of
  // other commands' sections are accepted.
  void check_keys() const;
  // The resolved configuration (every key read, with its value) as YAML text.
  std::string resolved_yaml() const;
  // The same as (dotted key, value) pairs sorted by key, each value as one line of YAML flow
  // text ("0.001", "[1, 2]"), for comparing two configurations key by key.
  std::vector<std::pair<std::string, std::string>> resolved_values() const;
  const std::string& source() const;

 private:
  template <typename T>
  void read_value(const std::string& key, T* value);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rpr
