#pragma once
// Shared pieces of the rpr subcommands: the common flags (--config, --set, --quiet,
// --verbose), logging set-up, and the error boundary that turns exceptions into one clear
// message and a non-zero exit code.

#include <functional>
#include <string>
#include <vector>

#include "util/run_lock.h"

namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace rpr {

struct CommonFlags {
  std::string config_path;             // --config FILE
  std::vector<std::string> overrides;  // --set key=value (repeatable)
  bool quiet = false;                  // --quiet: warnings and errors only, no progress
  bool verbose = false;                // --verbose: debug messages
};

// A CLI11 transform that maps a relative path which does not exist from the working directory
// to the shipped copy of it (util/install_paths.h), e.g. `--config configs/quick.yaml` or
// `--checkpoint models/synth_multiroom.pt` of an installed rpr.
CLI::Validator shipped_path_transform();

// Adds --config (shipped paths resolved), --set, --quiet and --verbose to a CLI11 app.
void add_common_flags(CLI::App& app, CommonFlags* flags);

// Configures spdlog (stderr, "[rpr] level: message").
void setup_logging(const CommonFlags& flags);

// Runs body(), mapping ConfigError to exit code 2, InputError and other exceptions to 1, with
// one "error: ..." line on stderr.
int run_guarded(const std::function<int()>& body);

// Parses the command line (--help and usage errors exit through CLI11 with its message and
// code), then runs body() under run_guarded.
int parse_and_run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// Locks the output directory `dir` for `command` ("rpr eval") before anything is written to it
// (util/run_lock.h: "<dir>/.rpr.lock", dir created), or throws InputError naming the live holder
// ("runs/x is in use by `rpr train` (PID 1234 on node1, since ...)"). A lock left by a process
// that died is taken over with a warning naming it, and the temporary files dead writers left
// under dir are removed. Keep the returned lock for the command's lifetime.
OutputLock lock_output_dir(const std::string& dir, const std::string& command);

// The same for outputs that appear by renaming a finished temporary directory onto `dir`
// (rpr synth): the lock file is "<dir>.lock" beside it.
OutputLock lock_output_beside(const std::string& dir, const std::string& command);

// Exit codes.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInputError = 1;
inline constexpr int kExitConfigError = 2;

}  // namespace rpr
