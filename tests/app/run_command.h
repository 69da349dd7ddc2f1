#pragma once
// Runs an rpr subcommand's entry point in-process with its stdout and stderr captured.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/commands.h"

namespace rpr::test {

struct CommandResult {
  int code;
  std::string out;
  std::string err;
};

// Calls entry(argc, argv) with argv = {name, args...}.
inline CommandResult run_command(int (*entry)(int, char**), const std::string& name,
                                 std::vector<std::string> args) {
  args.insert(args.begin(), name);
  std::vector<char*> argv;
  argv.reserve(args.size());
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code = entry(static_cast<int>(argv.size()), argv.data());
  std::string out = testing::internal::GetCapturedStdout();
  return CommandResult{code, std::move(out), testing::internal::GetCapturedStderr()};
}

// `rpr pairs ARGS...`.
inline CommandResult run_pairs(std::vector<std::string> args) {
  return run_command(pairs_main, "pairs", std::move(args));
}

}  // namespace rpr::test
