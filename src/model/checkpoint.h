#pragma once
// Saving and loading the parameters and buffers of a libtorch module with torch::serialize
// archives, under the module's own dotted names ("backbone.layer1.0.conv1.weight"), with a key
// and shape check: loading a state that does not match the module fails with an InputError that
// lists the missing keys, the unexpected keys and the keys whose shapes differ, and leaves the
// module unchanged. model/model.h builds the model checkpoint (architecture + state) on this.

#include <torch/torch.h>

#include <string>
#include <vector>

namespace rpr {

// How a stored state differs from a module's. Each entry reads "key [shape]" (missing,
// unexpected) or "key: stored [shape], model [shape]" (shape_differs).
struct StateMismatch {
  std::vector<std::string> missing;        // in the module, not in the state
  std::vector<std::string> unexpected;     // in the state, not in the module
  std::vector<std::string> shape_differs;  // in both, with different shapes

  bool empty() const { return missing.empty() && unexpected.empty() && shape_differs.empty(); }
  // "2 missing keys: a [3]; b [4]. 1 unexpected key: c [2, 2]. ..." listing at most
  // `max_listed` keys of each kind ("...; ... and 17 more").
  std::string describe(size_t max_listed = 12) const;
};

// Writes every parameter and buffer of `module` (recursively) into the archive.
void write_state(torch::serialize::OutputArchive& archive, const torch::nn::Module& module);

// Reads the tensors that write_state wrote into `module`'s parameters and buffers (copied in
// place, so optimisers holding them stay valid). When keys or shapes differ, throws InputError
// "<where>: state does not match the model: <StateMismatch::describe()>" and changes nothing.
void read_state(torch::serialize::InputArchive& archive, torch::nn::Module& module,
                const std::string& where);

// The mismatch between the archive's tensors and the module's (empty when they match).
StateMismatch compare_state(torch::serialize::InputArchive& archive,
                            const torch::nn::Module& module);

// Opens an archive file; throws InputError naming the file when it is missing or not a
// torch archive.
torch::serialize::InputArchive open_archive(const std::string& path);
// Writes an archive atomically (util/files.h AtomicFile); throws InputError naming the file.
void save_archive(torch::serialize::OutputArchive& archive, const std::string& path);

}  // namespace rpr
