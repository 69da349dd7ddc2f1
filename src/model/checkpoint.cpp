#include "model/checkpoint.h"

#include <map>
#include <sstream>

#include "util/error.h"
#include "util/files.h"

namespace rpr {
namespace {

struct NamedTensor {
  torch::Tensor tensor;
  bool is_buffer = false;
};

// Parameters and buffers by dotted name.
std::map<std::string, NamedTensor> module_state(const torch::nn::Module& module) {
  std::map<std::string, NamedTensor> state;
  for (const auto& item : module.named_parameters(/*recurse=*/true)) {
    state[item.key()] = {item.value(), false};
  }
  for (const auto& item : module.named_buffers(/*recurse=*/true)) {
    state[item.key()] = {item.value(), true};
  }
  return state;
}

std::map<std::string, torch::Tensor> archive_state(torch::serialize::InputArchive& archive) {
  std::map<std::string, torch::Tensor> state;
  for (const std::string& key : archive.keys()) {
    torch::Tensor tensor;
    if (archive.try_read(key, tensor, /*is_buffer=*/false) ||
        archive.try_read(key, tensor, /*is_buffer=*/true)) {
      state[key] = tensor;
    }
  }
  return state;
}

std::string shape(const torch::Tensor& t) { return str_cat(t.sizes()); }

StateMismatch compare(const std::map<std::string, torch::Tensor>& stored,
                      const std::map<std::string, NamedTensor>& model) {
  StateMismatch mismatch;
  for (const auto& [key, value] : model) {
    const auto it = stored.find(key);
    if (it == stored.end()) {
      mismatch.missing.push_back(str_cat(key, " ", shape(value.tensor)));
    } else if (!it->second.sizes().equals(value.tensor.sizes())) {
      mismatch.shape_differs.push_back(
          str_cat(key, ": stored ", shape(it->second), ", model ", shape(value.tensor)));
    }
  }
  for (const auto& [key, value] : stored) {
    if (model.count(key) == 0) mismatch.unexpected.push_back(str_cat(key, " ", shape(value)));
  }
  return mismatch;
}

void describe_list(std::ostringstream& out, const std::vector<std::string>& items,
                   const std::string& what, size_t max_listed, bool& first) {
  if (items.empty()) return;
  if (!first) out << ". ";
  first = false;
  out << items.size() << " " << what << ": ";
  for (size_t i = 0; i < items.size() && i < max_listed; ++i) out << (i ? "; " : "") << items[i];
  if (items.size() > max_listed) out << "; ... and " << items.size() - max_listed << " more";
}

}  // namespace

std::string StateMismatch::describe(size_t max_listed) const {
  std::ostringstream out;
  bool first = true;
  describe_list(out, missing, missing.size() == 1 ? "missing key" : "missing keys", max_listed,
                first);
  describe_list(out, unexpected, unexpected.size() == 1 ? "unexpected key" : "unexpected keys",
                max_listed, first);
  describe_list(out, shape_differs, shape_differs.size() == 1 ? "shape differs" : "shapes differ",
                max_listed, first);
  return out.str();
}

void write_state(torch::serialize::OutputArchive& archive, const torch::nn::Module& module) {
  for (const auto& [key, value] : module_state(module)) {
    archive.write(key, value.tensor.detach(), value.is_buffer);
  }
}

StateMismatch compare_state(torch::serialize::InputArchive& archive,
                            const torch::nn::Module& module) {
  return compare(archive_state(archive), module_state(module));
}

void read_state(torch::serialize::InputArchive& archive, torch::nn::Module& module,
                const std::string& where) {
  const std::map<std::string, torch::Tensor> stored = archive_state(archive);
  const std::map<std::string, NamedTensor> model = module_state(module);
  const StateMismatch mismatch = compare(stored, model);
  if (!mismatch.empty()) {
    throw InputError(str_cat(where, ": state does not match the model: ", mismatch.describe()));
  }
  torch::NoGradGuard no_grad;
  for (const auto& [key, value] : model) value.tensor.copy_(stored.at(key));
}

torch::serialize::InputArchive open_archive(const std::string& path) {
  if (!is_file(path)) throw InputError(str_cat(path, ": no such file"));
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw InputError(
        str_cat(path, ": not a readable torch archive (", e.what_without_backtrace(), ")"));
  } catch (const std::exception& e) {
    // The pickle and type parsers behind load_from also throw std::runtime_error, whose message
    // quotes the offending source over several lines: its first line is the reason.
    const std::string what = e.what();
    throw InputError(
        str_cat(path, ": not a readable torch archive (", what.substr(0, what.find('\n')), ")"));
  }
  return archive;
}

void save_archive(torch::serialize::OutputArchive& archive, const std::string& path) {
  // Serialised in memory first, then written atomically: libtorch's zip writer throws from its
  // destructor (std::terminate, exit 134) when its stream fails part-way, as on a full disk.
  std::string bytes;
  try {
    archive.save_to([&bytes](const void* data, size_t size) -> size_t {
      bytes.append(static_cast<const char*>(data), size);
      return size;
    });
  } catch (const c10::Error& e) {
    throw InputError(
        str_cat(path, ": cannot serialise the archive (", e.what_without_backtrace(), ")"));
  }
  write_bytes_atomic(path, bytes.data(), bytes.size());
}

}  // namespace rpr
