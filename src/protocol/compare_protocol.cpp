// rpr compare: the protocol check, field by field (protocol/compare.h).
#include <algorithm>
#include <map>
#include <sstream>

#include "protocol/compare.h"
#include "protocol/compare_internal.h"
#include "util/error.h"

namespace rpr {

using nlohmann::json;

namespace {

// "(absent)", 'text' for strings, the JSON text otherwise.
std::string value_text(const json* value) {
  if (!value) return "(absent)";
  if (value->is_string()) return "'" + value->get<std::string>() + "'";
  return value->dump();
}

// The protocol's leaves by dotted key (objects are walked, arrays are one value).
void flatten(const json& value, const std::string& prefix, std::map<std::string, json>* out) {
  if (value.is_object() && !value.empty()) {
    for (const auto& [key, child] : value.items()) flatten(child, key_path(prefix, key), out);
  } else {
    (*out)[prefix] = value;
  }
}

// The position of a key in the card's order of the protocol (as issue 9 lists the fields), the
// keys it does not know after them.
int key_rank(const std::string& key) {
  static const std::vector<std::string> order = {
      "kind",          "dataset",       "format",     "name",          "root",
      "train_source",  "test_source",   "overlap",    "method",        "near",
      "far",           "grid_u",        "grid_v",     "grid_depth",    "max_rotation_deg",
      "symmetric",     "depth",         "downsample", "stride",        "focal",
      "abs_tolerance", "rel_tolerance", "thresholds", "mase_reference"};
  return static_cast<int>(std::find(order.begin(), order.end(), key) - order.begin());
}

}  // namespace

// Orders dotted fields ("dataset.name") by key_rank of each component, then by name.
bool field_before(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string ka, kb;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(sa, ka, '.'));
    const bool more_b = static_cast<bool>(std::getline(sb, kb, '.'));
    if (!more_a || !more_b) return !more_a && more_b;
    if (ka != kb) return std::make_pair(key_rank(ka), ka) < std::make_pair(key_rank(kb), kb);
  }
}

// The object's keys in card order.
std::vector<std::string> ordered_keys(const json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.push_back(key);
  std::stable_sort(keys.begin(), keys.end(), field_before);
  return keys;
}

std::string difference_text(const ProtocolDifference& d, const std::string& reference_path,
                            const std::string& path) {
  return str_cat(d.field, ": ", d.reference_value, " in ", d.reference_run, " (", reference_path,
                 "), ", d.value, " in ", d.run, " (", path, ")");
}

std::vector<ProtocolDifference> protocol_differences(const CompareRun& reference,
                                                     const CompareRun& run) {
  std::vector<ProtocolDifference> out;
  if (!reference.protocol.is_object() || !run.protocol.is_object()) {
    const auto presence = [](const CompareRun& r) {
      return r.protocol.is_object() ? std::string("present") : std::string("(absent)");
    };
    out.push_back({"protocol", reference.name, presence(reference), run.name, presence(run)});
    return out;
  }
  std::map<std::string, json> a, b;
  flatten(reference.protocol, "", &a);
  flatten(run.protocol, "", &b);
  std::vector<std::string> fields;
  fields.reserve(a.size() + b.size());
  for (const auto& [key, value] : a) fields.push_back(key);
  for (const auto& [key, value] : b) {
    if (!a.count(key)) fields.push_back(key);
  }
  std::stable_sort(fields.begin(), fields.end(), field_before);
  for (const std::string& field : fields) {
    const auto ia = a.find(field), ib = b.find(field);
    const json* va = ia == a.end() ? nullptr : &ia->second;
    const json* vb = ib == b.end() ? nullptr : &ib->second;
    if (va && vb && *va == *vb) continue;
    out.push_back({field, reference.name, value_text(va), run.name, value_text(vb)});
  }
  if (reference.kind != run.kind && !a.count("kind")) {
    out.push_back({"kind", reference.name, "'" + to_string(reference.kind) + "'", run.name,
                   "'" + to_string(run.kind) + "'"});
  }
  return out;
}

}  // namespace rpr
