#include "app/command_keys.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>
#include <regex>
#include <stdexcept>

#include "app/cli.h"
#include "config/config.h"
#include "config/config_keys.h"
#include "config/options_io.h"
#include "data/pair_calibrate.h"
#include "util/error.h"
#include "util/text.h"
#ifdef RPR_WITH_TRAIN
#include "config/train_options_io.h"
#endif

namespace rpr {

namespace {

// The sections of rpr train's readers (read_train_config), shared by the commands that load a
// trained model's settings.
std::vector<std::string> with_training(std::vector<std::string> extra) {
  std::vector<std::string> sections = {"seed",   "threads", "dataset",    "overlap",
                                       "pairs",  "train",   "validation", "images",
                                       "loader", "model",   "loss",       "distributed"};
  sections.insert(sections.end(), extra.begin(), extra.end());
  return sections;
}

const std::map<std::string, std::vector<std::string>>& sections_by_command() {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"synth", {"seed", "threads", "synth"}},
      {"pairs", {"threads", "dataset", "overlap", "pairs"}},
      {"train", with_training({})},
      {"eval", with_training({"eval", "report"})},
      {"reloc", with_training({"reloc", "eval", "report"})},
      {"score", with_training({"eval", "report"})},
      {"generalize", with_training({"eval", "report", "synth", "generalize"})},
      {"compare", {}},
  };
  return table;
}

// The section a key belongs to: its first component ("seed" and "threads" are their own).
std::string section_of(std::string_view key) { return std::string(key.substr(0, key.find('.'))); }

bool in_sections(std::string_view key, const std::vector<std::string>& sections) {
  if (sections.empty()) return true;
  return std::find(sections.begin(), sections.end(), section_of(key)) != sections.end();
}

// The documented defaults: the readers' values on a configuration that sets only the required
// dataset root (and, for the depth scorer's keys, overlap.method: depth).
std::map<std::string, std::string> default_values() {
  std::map<std::string, std::string> values;
  // The second configuration reaches the keys read only with the depth scorer.
  for (const char* yaml :
       {"dataset:\n  root: /\n", "dataset:\n  root: /\noverlap:\n  method: depth\n"}) {
    Config config = Config::from_text(yaml);
    read_all_sections(config);
    for (const auto& [key, value] : config.resolved_values()) values.emplace(key, value);
  }
  return values;
}

// Numbers as a person writes them: 15 significant digits ("0.1", not the round-trip
// "0.10000000000000001" of the resolved config.yaml).
std::string tidy_numbers(const std::string& text) {
  static const std::regex number("-?[0-9]+\\.[0-9]+(e[-+]?[0-9]+)?");
  std::string out;
  auto last = text.cbegin();
  for (std::sregex_iterator it(text.begin(), text.end(), number), end; it != end; ++it) {
    out.append(last, text.cbegin() + it->position());
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.15g", std::stod(it->str()));
    out += buffer;
    last = text.cbegin() + it->position() + it->length();
  }
  out.append(last, text.cend());
  return out;
}

std::string default_text(const ConfigKey& key, const std::map<std::string, std::string>& values) {
  if (!key.default_note.empty()) return std::string(key.default_note);
  const auto it = values.find(std::string(key.key));
  if (it == values.end()) return "";
  return it->second == "\"\"" || it->second == "~" ? "\"\"" : tidy_numbers(it->second);
}

}  // namespace

const std::vector<std::string>& command_sections(const std::string& command) {
  const auto& table = sections_by_command();
  const auto it = table.find(command);
  if (it == table.end()) throw std::invalid_argument("unknown command '" + command + "'");
  return it->second;
}

const std::vector<std::string>& config_commands() {
  static const std::vector<std::string> commands = {"synth", "pairs", "train",     "eval",
                                                    "reloc", "score", "generalize"};
  return commands;
}

std::string config_help_footer(const std::string& command) {
  std::string list;
  for (const std::string& s : command_sections(command)) {
    list += (list.empty() ? "" : ", ") + s + (is_config_section(s) ? ".*" : "");
  }
  return str_cat("Config keys read: ", list,
                 ".\nOther commands' sections in the same file are accepted; an undeclared key "
                 "is an error.\n`rpr keys ",
                 command, "` lists these keys with their types, defaults and meanings.");
}

void read_all_sections(Config& config) {
  const DatasetOptions dataset = read_dataset_options(config);
  read_pair_mining_options(config, dataset.format);
  std::string anchor_split = "train";  // the defaults of rpr pairs (pairs_command.cpp)
  std::string query_split = "train";
  config.read("pairs.anchor_split", &anchor_split);
  config.read("pairs.query_split", &query_split);
  read_calibration_options(config);
  read_synth_options(config);
  read_eval_run_options(config);
  read_reloc_run_options(config, dataset.format);
  read_generalize_options(config);
#ifdef RPR_WITH_TRAIN
  read_train_config(config);
#endif
}

std::string describe_keys(const std::vector<std::string>& sections, bool markdown) {
  const std::map<std::string, std::string> values = default_values();
  std::string out;
  std::string current;
  for (const ConfigKey& key : config_keys()) {
    if (!in_sections(key.key, sections)) continue;
    const std::string section = key.key.find('.') == std::string_view::npos
                                    ? std::string("top level")
                                    : section_of(key.key);
    const std::string def = default_text(key, values);
    if (markdown) {
      if (section != current) {
        out += str_cat(current.empty() ? "" : "\n", "**", section, "**\n\n",
                       "| key | type | default | meaning |\n|---|---|---|---|\n");
      }
      std::string escaped_help(key.help);
      for (size_t p = 0; (p = escaped_help.find('|', p)) != std::string::npos; p += 2) {
        escaped_help.replace(p, 1, "\\|");
      }
      out += str_cat("| `", key.key, "` | ", to_string(key.type), " | ",
                     def.empty() ? "" : "`" + def + "`", " | ", escaped_help, " |\n");
    } else {
      if (section != current) out += str_cat(current.empty() ? "" : "\n", "[", section, "]\n");
      char line[512];
      std::snprintf(line, sizeof(line), "  %-34s %-16s %-22s %s\n", std::string(key.key).c_str(),
                    to_string(key.type).c_str(), def.c_str(), std::string(key.help).c_str());
      out += line;
    }
    current = section;
  }
  return out;
}

int keys_main(int argc, char** argv) {
  CLI::App app(
      "List the configuration keys (declared once in src/config/config_keys.cpp): type, default "
      "and meaning. One YAML file may hold every command's sections.",
      "rpr keys");
  std::vector<std::string> names;
  bool markdown = false;
  app.add_option("names", names,
                 "Commands (their sections) or sections to list, e.g. train, eval, overlap; "
                 "none: every key");
  app.add_flag("--markdown", markdown,
               "Markdown tables (the key reference of docs/configuration.md)");
  return parse_and_run(app, argc, argv, [&] {
    std::vector<std::string> sections;
    for (const std::string& name : names) {
      if (sections_by_command().count(name)) {
        const auto& s = command_sections(name);
        sections.insert(sections.end(), s.begin(), s.end());
      } else if (is_config_section(name) || find_config_key(name) != nullptr) {
        sections.push_back(name);
      } else {
        throw ConfigError(str_cat("rpr keys: '", name,
                                  "' is neither a command that reads a config nor a section"));
      }
    }
    if (!names.empty() && sections.empty()) {
      std::printf("(this command reads no config)\n");
      return kExitOk;
    }
    std::fputs(describe_keys(sections, markdown).c_str(), stdout);
    return kExitOk;
  });
}

}  // namespace rpr
