#include "config/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "config/config_keys.h"
#include "util/error.h"
#include "util/text.h"

namespace rpr {

namespace {

// A list index in a key path ("datasets.1.root").
bool parse_index(const std::string& text, size_t* index) {
  if (text.empty() || text.size() > 9) return false;
  size_t value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + static_cast<size_t>(c - '0');
  }
  *index = value;
  return true;
}

// Throws ConfigError when a mapping in `node` (recursively) holds the same key twice: yaml-cpp
// keeps both entries and answers lookups with the first, so the second would be ignored.
void check_duplicate_keys(const YAML::Node& node, const std::string& prefix,
                          const std::string& source) {
  const auto line_of = [](const YAML::Node& n) { return n.Mark().line + 1; };
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      check_duplicate_keys(node[i], str_cat(prefix, prefix.empty() ? "" : ".", i), source);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Node> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) continue;  // reported as not a key name by Config::Impl::key_name
    const std::string name = item.first.Scalar();
    const std::string key = prefix.empty() ? name : str_cat(prefix, ".", name);
    const auto [first, inserted] = seen.emplace(name, item.first);
    if (!inserted) {
      throw ConfigError(str_cat(source, ":", line_of(item.first), ": key '", key,
                                "' is given twice in one mapping (lines ", line_of(first->second),
                                " and ", line_of(item.first), "); keep one of them"));
    }
    check_duplicate_keys(item.second, key, source);
  }
}

}  // namespace

struct Config::Impl {
  YAML::Node root = YAML::Node(YAML::NodeType::Map);
  YAML::Node resolved = YAML::Node(YAML::NodeType::Map);
  std::string source = "<defaults>";

  // Returns the node at "a.b.c" (or an undefined node). Recursion with fresh handles, because
  // assigning one yaml-cpp Node to another rewrites the tree instead of rebinding.
  static YAML::Node find_in(const YAML::Node& node, std::string_view key) {
    const size_t dot = key.find('.');
    const std::string part(key.substr(0, dot));
    if (node.IsSequence()) {  // "datasets.1.root": element 1 of a list
      size_t index = 0;
      if (!parse_index(part, &index) || index >= node.size()) {
        return YAML::Node(YAML::NodeType::Undefined);
      }
      const YAML::Node element = node[index];
      if (dot == std::string_view::npos) return element;
      return find_in(element, key.substr(dot + 1));
    }
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = node[part];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    if (dot == std::string_view::npos) return child;
    return find_in(child, key.substr(dot + 1));
  }
  YAML::Node find(const std::string& key) const { return find_in(root, key); }

  // Sets "a.b.c" (creating maps on the way; a numeric part indexes a list, "datasets.1.root":
  // an element of the list, or a new one appended when the index equals the list's length).
  // From the user (--set, `checked`), an index beyond that is a ConfigError naming `full_key`
  // (the whole path); the resolved tree (keys read in list order) is extended with empty
  // mappings up to the index.
  static void set_path(YAML::Node node, const std::string& key, const YAML::Node& value,
                       const std::string& full_key, bool checked) {
    const size_t dot = key.find('.');
    const std::string head = key.substr(0, dot);
    size_t index = 0;
    const bool indexed = node.IsSequence() && parse_index(head, &index);
    if (indexed) {
      if (checked && index > node.size()) {
        throw ConfigError(str_cat("key '", full_key, "': list index ", index, " is beyond the ",
                                  node.size(), " element(s) of the list (expected 0 to ",
                                  node.size(), ", the last to append one)"));
      }
      while (node.size() <= index) node.push_back(YAML::Node(YAML::NodeType::Map));
    }
    if (dot == std::string::npos) {
      if (indexed) {
        node[index] = value;
      } else {
        node[head] = value;
      }
      return;
    }
    const std::string rest = key.substr(dot + 1);
    size_t next_index = 0;
    const bool next_is_index = parse_index(rest.substr(0, rest.find('.')), &next_index);
    const YAML::Node child = indexed ? node[index] : node[head];
    if (!child || (next_is_index ? !child.IsSequence() : !child.IsMap())) {
      const YAML::Node fresh(next_is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
      if (indexed) {
        node[index] = fresh;
      } else {
        node[head] = fresh;
      }
    }
    set_path(indexed ? node[index] : node[head], rest, value, full_key, checked);
  }

  // The name of a mapping key. YAML allows a mapping, a sequence or null as a key
  // ("? a: 1"); a config does not: ConfigError naming the line and the section.
  std::string key_name(const YAML::Node& key, const std::string& section) const {
    if (key.IsScalar()) return key.Scalar();
    const YAML::Mark mark = key.Mark();
    throw ConfigError(str_cat(
        source, mark.line >= 0 ? str_cat(":", mark.line + 1) : "", ": ",
        section.empty() ? std::string("a top-level key") : "a key in section '" + section + "'",
        " is ",
        key.IsMap()        ? "a mapping"
        : key.IsSequence() ? "a sequence"
                           : "null",
        "; expected a key name"));
  }

  std::string where(const std::string& key, const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0 && source != "<defaults>" && !source.empty()) {
      return str_cat(source, ":", mark.line + 1, ": key '", key, "'");
    }
    return str_cat(source, ": key '", key, "'");
  }

  [[noreturn]] void type_error(const std::string& key, const YAML::Node& node,
                               const std::string& expected) const {
    std::string found;
    if (node.IsScalar()) {
      found = "'" + node.Scalar() + "'";
    } else if (node.IsMap()) {
      found = "a mapping";
    } else if (node.IsSequence()) {
      found = "a sequence";
    } else {
      found = "null";
    }
    throw ConfigError(str_cat(where(key, node), ": expected ", expected, ", got ", found));
  }

  // Returns the node of a declared key (false when absent or null). Reading a key that is not
  // declared in config/config_keys.cpp with this type is a programming error.
  bool fetch(const std::string& key, KeyType type, YAML::Node* out) const {
    const ConfigKey* spec = find_config_key(key);
    if (spec == nullptr || spec->type != type) {
      throw std::logic_error(
          str_cat("config key '", key, "' is read as a ", to_string(type), " but ",
                  spec ? "declared as a " + to_string(spec->type) : std::string("not declared"),
                  " in config/config_keys.cpp"));
    }
    YAML::Node node = find(key);
    if (!node.IsDefined() || node.IsNull()) return false;
    *out = node;
    return true;
  }
};

Config::Config() : impl_(std::make_unique<Impl>()) {}
Config::~Config() = default;
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;

Config Config::from_text(const std::string& yaml, const std::string& source) {
  Config config;
  config.impl_->source = source;
  try {
    YAML::Node node = YAML::Load(yaml);
    if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
    if (!node.IsMap()) throw ConfigError(str_cat(source, ": expected a mapping at the top level"));
    check_duplicate_keys(node, "", source);
    config.impl_->root = node;
  } catch (const YAML::Exception& e) {
    throw ConfigError(str_cat(source, ":", e.mark.line + 1, ": invalid YAML (", e.msg, ")"));
  }
  return config;
}

Config Config::load(const std::string& path, const std::vector<std::string>& overrides) {
  Config config;
  if (!path.empty()) {
    std::string text;
    try {
      const std::vector<std::string> lines = read_lines(path);
      for (const std::string& line : lines) text += line + "\n";
    } catch (const InputError&) {
      throw ConfigError(str_cat(path, ": config file not found or unreadable"));
    }
    config = from_text(text, path);
  }
  for (const std::string& item : overrides) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError(str_cat("--set '", item, "': expected key.path=value"));
    }
    const std::string key(trim(item.substr(0, eq)));
    YAML::Node value;
    try {
      value = YAML::Load(item.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError(str_cat("--set '", item, "': value is not valid YAML (", e.msg, ")"));
    }
    check_duplicate_keys(value, key, str_cat("--set '", item, "'"));
    Impl::set_path(config.impl_->root, key, value, key, /*checked=*/true);
  }
  return config;
}

namespace {

// Each decode parses one node as a key's type; false when the node is not of that type.
bool decode(const YAML::Node& node, double* value) {
  return node.IsScalar() && parse_double(node.Scalar(), value) && std::isfinite(*value);
}

bool decode(const YAML::Node& node, int* value) {
  double parsed = 0.0;
  if (!node.IsScalar() || !parse_double(node.Scalar(), &parsed) || parsed != std::floor(parsed) ||
      std::abs(parsed) > 2e9) {
    return false;
  }
  *value = static_cast<int>(parsed);
  return true;
}

bool decode(const YAML::Node& node, bool* value) {
  return node.IsScalar() && YAML::convert<bool>::decode(node, *value);
}

bool decode(const YAML::Node& node, std::string* value) {
  if (!node.IsScalar()) return false;
  *value = node.Scalar();
  return true;
}

template <typename T>
bool decode(const YAML::Node& node, std::vector<T>* value) {
  if (!node.IsSequence()) return false;
  std::vector<T> parsed;
  for (const YAML::Node& item : node) {
    T v{};
    if (!decode(item, &v)) return false;
    parsed.push_back(v);
  }
  *value = parsed;
  return true;
}

template <typename T>
struct KeyTraits;
template <>
struct KeyTraits<double> {
  static constexpr KeyType kType = KeyType::kNumber;
  static constexpr const char* kExpected = "a finite number";
};
template <>
struct KeyTraits<int> {
  static constexpr KeyType kType = KeyType::kInteger;
  static constexpr const char* kExpected = "an integer";
};
template <>
struct KeyTraits<bool> {
  static constexpr KeyType kType = KeyType::kBool;
  static constexpr const char* kExpected = "true or false";
};
template <>
struct KeyTraits<std::string> {
  static constexpr KeyType kType = KeyType::kString;
  static constexpr const char* kExpected = "a string";
};
template <>
struct KeyTraits<std::vector<double>> {
  static constexpr KeyType kType = KeyType::kNumbers;
  static constexpr const char* kExpected = "a list of finite numbers";
};
template <>
struct KeyTraits<std::vector<std::string>> {
  static constexpr KeyType kType = KeyType::kStrings;
  static constexpr const char* kExpected = "a list of strings";
};

YAML::Node to_node(double v) { return YAML::Node(v); }
YAML::Node to_node(int v) { return YAML::Node(v); }
YAML::Node to_node(bool v) { return YAML::Node(v); }
YAML::Node to_node(const std::string& v) { return YAML::Node(v); }
template <typename T>
YAML::Node to_node(const std::vector<T>& values) {
  YAML::Node out(YAML::NodeType::Sequence);
  for (const T& v : values) out.push_back(v);
  return out;
}

// Checks that `node` holds a value of `type` (a key present in a file but read by another
// command).
template <typename T>
bool holds(const YAML::Node& node) {
  T value{};
  return decode(node, &value);
}

bool holds(const YAML::Node& node, KeyType type) {
  switch (type) {
    case KeyType::kNumber:
      return holds<double>(node);
    case KeyType::kInteger:
      return holds<int>(node);
    case KeyType::kBool:
      return holds<bool>(node);
    case KeyType::kString:
      return holds<std::string>(node);
    case KeyType::kNumbers:
      return holds<std::vector<double>>(node);
    case KeyType::kStrings:
      return holds<std::vector<std::string>>(node);
    case KeyType::kSections:
      return node.IsSequence();
  }
  return false;
}

const char* expected_text(KeyType type) {
  switch (type) {
    case KeyType::kNumber:
      return KeyTraits<double>::kExpected;
    case KeyType::kInteger:
      return KeyTraits<int>::kExpected;
    case KeyType::kBool:
      return KeyTraits<bool>::kExpected;
    case KeyType::kString:
      return KeyTraits<std::string>::kExpected;
    case KeyType::kNumbers:
      return KeyTraits<std::vector<double>>::kExpected;
    case KeyType::kStrings:
      return KeyTraits<std::vector<std::string>>::kExpected;
    case KeyType::kSections:
      return "a list of mappings";
  }
  return "?";
}

}  // namespace

template <typename T>
void Config::read_value(const std::string& key, T* value) {
  YAML::Node node;
  if (impl_->fetch(key, KeyTraits<T>::kType, &node)) {
    T parsed{};
    if (!decode(node, &parsed)) impl_->type_error(key, node, KeyTraits<T>::kExpected);
    *value = parsed;
  }
  Impl::set_path(impl_->resolved, key, to_node(*value), key, /*checked=*/false);
}

void Config::read(const std::string& key, double* value) { read_value(key, value); }
void Config::read(const std::string& key, int* value) { read_value(key, value); }
void Config::read(const std::string& key, bool* value) { read_value(key, value); }
void Config::read(const std::string& key, std::string* value) { read_value(key, value); }
void Config::read(const std::string& key, std::vector<double>* value) { read_value(key, value); }
void Config::read(const std::string& key, std::vector<std::string>* value) {
  read_value(key, value);
}

bool Config::has(const std::string& key) const {
  const YAML::Node node = impl_->find(key);
  return node.IsDefined() && !node.IsNull();
}

size_t Config::list_size(const std::string& key) const {
  if (!is_config_list(key)) {
    throw std::logic_error(str_cat("config key '", key, "' is not declared as a list of sections"));
  }
  const YAML::Node node = impl_->find(key);
  if (!node.IsDefined() || node.IsNull()) return 0;
  if (!node.IsSequence()) impl_->type_error(key, node, "a list");
  return node.size();
}

std::vector<std::string> Config::children(const std::string& section) const {
  std::vector<std::string> names;
  const YAML::Node node = impl_->find(section);
  if (!node.IsDefined() || !node.IsMap()) return names;
  for (const auto& item : node) names.push_back(impl_->key_name(item.first, section));
  return names;
}

void Config::record(const std::string& key, const std::string& value) {
  Impl::set_path(impl_->resolved, key, YAML::Node(value), key, /*checked=*/false);
}

void Config::check_keys() const {
  std::vector<std::string> unknown;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& node,
                                                                        const std::string& prefix) {
    for (const auto& item : node) {
      const std::string name = impl_->key_name(item.first, prefix);
      const std::string key = prefix.empty() ? name : prefix + "." + name;
      const YAML::Node& value = item.second;
      if (is_config_list(key)) {
        if (value.IsNull()) continue;
        if (!value.IsSequence()) impl_->type_error(key, value, "a list of mappings");
        for (size_t i = 0; i < value.size(); ++i) {
          if (!value[i].IsMap()) impl_->type_error(str_cat(key, ".", i), value[i], "a mapping");
          walk(value[i], str_cat(key, ".", i));
        }
      } else if (const ConfigKey* spec = find_config_key(key)) {
        if (!value.IsNull() && !holds(value, spec->type)) {
          impl_->type_error(key, value, expected_text(spec->type));
        }
      } else if (is_config_section(key)) {
        if (value.IsMap()) {
          walk(value, key);
        } else if (!value.IsNull()) {
          impl_->type_error(key, value, "a mapping (a config section)");
        }
      } else {
        const std::string closest = closest_config_key(key);
        std::string place = impl_->where(key, item.first);
        place = place.substr(0, place.rfind(": key '"));
        unknown.push_back(str_cat(place, ": unknown config key '", key, "'",
                                  closest.empty() ? "" : " (did you mean '" + closest + "'?)"));
      }
    }
  };
  walk(impl_->root, "");
  if (unknown.size() == 1) throw ConfigError(unknown.front() + "; `rpr keys` lists every key");
  if (!unknown.empty()) {
    std::string list;
    for (const std::string& entry : unknown) list += "\n  " + entry;
    throw ConfigError(
        str_cat(unknown.size(), " unknown config keys (`rpr keys` lists every key):", list));
  }
}

std::string Config::resolved_yaml() const {
  YAML::Emitter out;
  out << impl_->resolved;
  return std::string(out.c_str()) + "\n";
}

std::vector<std::pair<std::string, std::string>> Config::resolved_values() const {
  std::vector<std::pair<std::string, std::string>> values;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& node,
                                                                        const std::string& prefix) {
    if (node.IsMap()) {
      for (const auto& item : node) {
        const std::string key = item.first.as<std::string>();
        walk(item.second, prefix.empty() ? key : prefix + "." + key);
      }
      return;
    }
    YAML::Emitter out;
    out << YAML::Flow << node;
    values.emplace_back(prefix, out.c_str());
  };
  walk(impl_->resolved, "");
  std::sort(values.begin(), values.end());
  return values;
}

const std::string& Config::source() const { return impl_->source; }

}  // namespace rpr
