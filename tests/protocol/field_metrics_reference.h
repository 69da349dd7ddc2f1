#pragma once
// The numpy second implementation of the field's metrics (field_metrics_reference.py), run on
// a JSON input: {"mapfree": [{name, scenes, queries}], "pose_auc": [{name, epsilon, pairs}]}.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_util.h"

namespace rpr::test {

// The script's output ({"mapfree": {name: metrics}, "pose_auc": {name: aucs}}); a failed run is
// a test failure naming the command, and gives null.
inline nlohmann::json field_metrics_reference(const nlohmann::json& input) {
  TempDir dir;
  write_file(dir.file("in.json"), input.dump());
  const std::string command = "/usr/bin/python3 " + source_dir() +
                              "/tests/protocol/field_metrics_reference.py " + dir.file("in.json") +
                              " " + dir.file("out.json");
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << command;
    return nullptr;
  }
  std::ifstream in(dir.file("out.json"));
  return nlohmann::json::parse(in);
}

}  // namespace rpr::test
