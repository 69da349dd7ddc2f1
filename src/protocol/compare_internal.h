#pragma once
// Helpers shared by the files of rpr compare (compare.cpp: ranks and the comparison;
// compare_schema.cpp: reading metrics.json; compare_protocol.cpp: the protocol check;
// compare_output.cpp: the card). Not part of the protocol library's interface.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "protocol/compare.h"

namespace rpr {

// The baselines a run of each kind may carry, after "model".
std::vector<std::string> baseline_sources(RunKind kind);

// Throws InputError "<file>: key '<key>': expected <expected>, found <what found is>".
[[noreturn]] void bad_key(const std::string& file, const std::string& key,
                          const std::string& expected, const nlohmann::json* found);

// "parent.child" ("child" when parent is empty).
std::string key_path(const std::string& parent, const std::string& child);

// The whole file; throws InputError naming it when it cannot be read.

// The object's keys in the card's order of protocol fields.
std::vector<std::string> ordered_keys(const nlohmann::json& object);

// "<field>: <value> in <run> (<path>), <value> in <run> (<path>)".
std::string difference_text(const ProtocolDifference& d, const std::string& reference_path,
                            const std::string& path);

}  // namespace rpr
