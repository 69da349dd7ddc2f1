#pragma once
// The one declaration of every configuration key (issue 11, item 4; COLMAP's OptionManager
// registers each option once in the same way). The table in config_keys.cpp serves:
// - reading: Config::read refuses a key that is not declared here with the read's type (a
//   programming error, caught by the tests, which run every command's reader);
// - validation: Config::check_keys accepts every declared key in a file, whichever command reads
//   it, checks its value's type, and refuses anything else, naming the key path, the line and
//   the closest declared key;
// - the resolved config.yaml (the keys a command read, with their values, defaults included);
// - `rpr keys` and each command's --help footer (app/command_keys.h), and the key
//   reference of docs/configuration.md (a test checks that it documents exactly these keys).
//
// A key is a dotted path ("train.lr"). A final component "*" declares a family of keys whose
// last name is free ("generalize.checkpoints.*": one checkpoint per scene name). A key of type
// kSections is a list whose elements are mappings of other sections' keys: each element of
// `datasets` takes the dataset.* keys and an `overlap` section ("datasets.1.root" is declared by
// dataset.root, "datasets.1.overlap.far" by overlap.far).

#include <string>
#include <string_view>
#include <vector>

namespace rpr {

enum class KeyType { kNumber, kInteger, kBool, kString, kNumbers, kStrings, kSections };

// "number", "integer", "bool", "string", "list of numbers", "list of strings",
// "list of sections".
std::string to_string(KeyType type);

struct ConfigKey {
  std::string_view key;   // dotted path, e.g. "overlap.near"
  KeyType type;           // the value's type
  std::string_view help;  // one line: what the key does (units, accepted values)
  // The default as documented when it is not simply the reader's value on an empty config
  // (e.g. "indoor 0.1, outdoor 1" or "required"); empty otherwise.
  std::string_view default_note = {};
};

// Every declared key, grouped by section in the order docs/configuration.md lists them.
const std::vector<ConfigKey>& config_keys();

// The declaration of `key` (exact, or a "*" family matching it); nullptr when undeclared.
const ConfigKey* find_config_key(std::string_view key);

// True when `prefix` is a section: some declared key starts with "<prefix>.".
bool is_config_section(std::string_view prefix);

// True when `key` is declared as a list of sections (kSections).
bool is_config_list(std::string_view key);

// The declared key or section closest to `key` by edit distance (for "did you mean"); empty when
// none is close (distance > 1/3 of the key's length).
std::string closest_config_key(std::string_view key);

}  // namespace rpr
