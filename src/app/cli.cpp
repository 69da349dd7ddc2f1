#include "app/cli.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "util/error.h"
#include "util/files.h"
#include "util/install_paths.h"

namespace rpr {

CLI::Validator shipped_path_transform() {
  return CLI::Validator(
      [](std::string& path) {
        path = resolve_shipped_path(path);
        return std::string();
      },
      "", "shipped path");
}

void add_common_flags(CLI::App& app, CommonFlags* flags) {
  app.add_option("-c,--config", flags->config_path,
                 "YAML configuration file (a shipped one, e.g. configs/quick.yaml, from anywhere)")
      ->transform(shipped_path_transform());
  app.add_option("--set", flags->overrides,
                 "Override a config key, e.g. --set overlap.far=4 (repeatable)")
      ->take_all();
  app.add_flag("-q,--quiet", flags->quiet, "Only warnings and errors; no progress bar");
  app.add_flag("-v,--verbose", flags->verbose, "Debug messages");
}

void setup_logging(const CommonFlags& flags) {
  spdlog::drop("rpr");
  auto logger = spdlog::stderr_color_mt("rpr");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$: %v");
  spdlog::set_level(flags.quiet     ? spdlog::level::warn
                    : flags.verbose ? spdlog::level::debug
                                    : spdlog::level::info);
}

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitConfigError;
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitInputError;
  }
}

namespace {

void report_takeover(const OutputLock& lock) {
  if (lock.stale()) {
    spdlog::warn("{}: took over the lock left by {}, which is no longer running", lock.lock_file(),
                 lock.stale()->describe());
  }
}

}  // namespace

OutputLock lock_output_dir(const std::string& dir, const std::string& command) {
  OutputLock lock = OutputLock::directory(dir, command);
  report_takeover(lock);
  const size_t removed = remove_stale_temp_files(dir);
  if (removed > 0) {
    spdlog::info("{}: removed {} temporary file(s) left by interrupted writers", dir, removed);
  }
  return lock;
}

OutputLock lock_output_beside(const std::string& dir, const std::string& command) {
  OutputLock lock = OutputLock::beside(dir, command);
  report_takeover(lock);
  return lock;
}

int parse_and_run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return run_guarded(body);
}

}  // namespace rpr
