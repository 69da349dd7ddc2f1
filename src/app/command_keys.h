#pragma once
// Which config sections each rpr command reads, and `rpr keys`: the declared keys
// (config/config_keys.h) with their types, defaults and meanings, for a terminal, for a command's
// --help footer, or as the Markdown reference of docs/configuration.md. A test checks that each
// command's readers read only keys of its sections and that docs/configuration.md holds exactly it.

#include <string>
#include <vector>

namespace rpr {

class Config;

// The sections (key prefixes, "seed" and "threads" for the top-level keys) that `command`
// reads; empty for a command without a config (compare). Throws std::invalid_argument for an
// unknown command.
const std::vector<std::string>& command_sections(const std::string& command);

// The commands that read a config, in the order of `rpr --help`.
const std::vector<std::string>& config_commands();

// The --help footer of `command`: its sections and where their keys are listed.
std::string config_help_footer(const std::string& command);

// Runs every section reader on `config` (the keys they read are recorded as resolved, with
// their defaults when absent); readers of the torch layers only when they are built.
void read_all_sections(Config& config);

// Each declared key of the given sections (all when empty) with its type, default and meaning:
// aligned text for a terminal, or Markdown tables (one per section) for docs/configuration.md.
std::string describe_keys(const std::vector<std::string>& sections, bool markdown);

// rpr keys [COMMAND | SECTION ...] [--markdown]
int keys_main(int argc, char** argv);

}  // namespace rpr
