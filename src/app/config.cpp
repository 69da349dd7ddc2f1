#include "app/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "util/error.h"
#include "util/text.h"

namespace rpr {

struct Config::Impl {
  YAML::Node root = YAML::Node(YAML::NodeType::Map);
  YAML::Node resolved = YAML::Node(YAML::NodeType::Map);
  std::set<std::string> used;
  std::string source = "<defaults>";

  // Returns the node at "a.b.c" (or an undefined node). Recursion with fresh handles, because
  // assigning one yaml-cpp Node to another rewrites the tree instead of rebinding.
  static YAML::Node find_in(const YAML::Node& node, std::string_view key) {
    const size_t dot = key.find('.');
    const std::string part(key.substr(0, dot));
    if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = node[part];
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    if (dot == std::string_view::npos) return child;
    return find_in(child, key.substr(dot + 1));
  }
  YAML::Node find(const std::string& key) const { return find_in(root, key); }

  static void set_path(YAML::Node node, const std::string& key, const YAML::Node& value) {
    const size_t dot = key.find('.');
    if (dot == std::string::npos) {
      node[key] = value;
      return;
    }
    const std::string head = key.substr(0, dot);
    if (!node[head] || !node[head].IsMap()) node[head] = YAML::Node(YAML::NodeType::Map);
    set_path(node[head], key.substr(dot + 1), value);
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

  template <typename T>
  bool fetch(const std::string& key, YAML::Node* out) {
    used.insert(key);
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
    Impl::set_path(config.impl_->root, key, value);
  }
  return config;
}

void Config::read(const std::string& key, double* value) {
  YAML::Node node;
  if (impl_->fetch<double>(key, &node)) {
    double parsed = 0.0;
    if (!node.IsScalar() || !parse_double(node.Scalar(), &parsed) || !std::isfinite(parsed)) {
      impl_->type_error(key, node, "a finite number");
    }
    *value = parsed;
  }
  Impl::set_path(impl_->resolved, key, YAML::Node(*value));
}

void Config::read(const std::string& key, int* value) {
  YAML::Node node;
  if (impl_->fetch<int>(key, &node)) {
    double parsed = 0.0;
    if (!node.IsScalar() || !parse_double(node.Scalar(), &parsed) || parsed != std::floor(parsed) ||
        std::abs(parsed) > 2e9) {
      impl_->type_error(key, node, "an integer");
    }
    *value = static_cast<int>(parsed);
  }
  Impl::set_path(impl_->resolved, key, YAML::Node(*value));
}

void Config::read(const std::string& key, bool* value) {
  YAML::Node node;
  if (impl_->fetch<bool>(key, &node)) {
    bool parsed = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, parsed)) {
      impl_->type_error(key, node, "true or false");
    }
    *value = parsed;
  }
  Impl::set_path(impl_->resolved, key, YAML::Node(*value));
}

void Config::read(const std::string& key, std::string* value) {
  YAML::Node node;
  if (impl_->fetch<std::string>(key, &node)) {
    if (!node.IsScalar()) impl_->type_error(key, node, "a string");
    *value = node.Scalar();
  }
  Impl::set_path(impl_->resolved, key, YAML::Node(*value));
}

void Config::read(const std::string& key, std::vector<double>* value) {
  YAML::Node node;
  if (impl_->fetch<std::vector<double>>(key, &node)) {
    if (!node.IsSequence()) impl_->type_error(key, node, "a list of numbers");
    std::vector<double> parsed;
    for (const YAML::Node& item : node) {
      double v = 0.0;
      if (!item.IsScalar() || !parse_double(item.Scalar(), &v) || !std::isfinite(v)) {
        impl_->type_error(key, item, "a list of finite numbers");
      }
      parsed.push_back(v);
    }
    *value = parsed;
  }
  YAML::Node out(YAML::NodeType::Sequence);
  for (double v : *value) out.push_back(v);
  Impl::set_path(impl_->resolved, key, out);
}

void Config::read(const std::string& key, std::vector<std::string>* value) {
  YAML::Node node;
  if (impl_->fetch<std::vector<std::string>>(key, &node)) {
    if (!node.IsSequence()) impl_->type_error(key, node, "a list of strings");
    std::vector<std::string> parsed;
    for (const YAML::Node& item : node) {
      if (!item.IsScalar()) impl_->type_error(key, item, "a list of strings");
      parsed.push_back(item.Scalar());
    }
    *value = parsed;
  }
  YAML::Node out(YAML::NodeType::Sequence);
  for (const std::string& v : *value) out.push_back(v);
  Impl::set_path(impl_->resolved, key, out);
}

bool Config::has(const std::string& key) const {
  const YAML::Node node = impl_->find(key);
  return node.IsDefined() && !node.IsNull();
}

void Config::record(const std::string& key, const std::string& value) {
  Impl::set_path(impl_->resolved, key, YAML::Node(value));
}

void Config::check_unused() const {
  std::vector<std::string> unknown;
  // Walks the tree; a leaf (or a whole sub-map) no read consumed is unknown.
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& node,
                                                                        const std::string& prefix) {
    if (!prefix.empty() && impl_->used.count(prefix)) return;
    if (node.IsMap()) {
      bool any_used_below = prefix.empty();
      for (const std::string& used : impl_->used) {
        if (used.compare(0, prefix.size() + 1, prefix + ".") == 0) any_used_below = true;
      }
      if (!any_used_below) {
        unknown.push_back(prefix);
        return;
      }
      for (const auto& item : node) {
        const std::string key = item.first.as<std::string>();
        walk(item.second, prefix.empty() ? key : prefix + "." + key);
      }
      return;
    }
    unknown.push_back(prefix);
  };
  walk(impl_->root, "");
  if (!unknown.empty()) {
    std::string list;
    for (const std::string& key : unknown) list += (list.empty() ? "'" : ", '") + key + "'";
    throw ConfigError(str_cat(impl_->source, ": unknown config key ", list,
                              " (see the README for the keys each command reads)"));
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
