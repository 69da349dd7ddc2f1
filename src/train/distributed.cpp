#include "train/distributed.h"

#include <cerrno>
#include <chrono>
#include <cstdlib>

#include "util/error.h"

#ifdef RPR_WITH_GLOO
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#endif

namespace rpr {

namespace {

// Reads an integer environment variable; false when unset.
bool env_int(const char* name, int* value) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || parsed < 0 || parsed > 1000000) {
    throw ConfigError(str_cat("environment variable ", name,
                              ": expected a non-negative integer, got '", text, "'"));
  }
  *value = static_cast<int>(parsed);
  return true;
}

// c10::Error's what() carries a C++ backtrace; the message alone is enough for a user.
[[maybe_unused]] std::string message_of(const std::exception& e) {
  if (const auto* c10_error = dynamic_cast<const c10::Error*>(&e)) {
    return c10_error->what_without_backtrace();
  }
  return e.what();
}

[[maybe_unused]] bool is_loopback(const std::string& address) {
  return address == "localhost" || address.rfind("127.", 0) == 0 || address == "::1";
}

}  // namespace

void DistributedOptions::check() const {
  if (world_size < 1) throw ConfigError(str_cat("world_size must be >= 1 (got ", world_size, ")"));
  if (rank < 0 || rank >= world_size) {
    throw ConfigError(
        str_cat("rank must be in [0, world_size) = [0, ", world_size, ") (got ", rank, ")"));
  }
  if (master_port < 1 || master_port > 65535) {
    throw ConfigError(str_cat("master_port must be in [1, 65535] (got ", master_port, ")"));
  }
  if (master_addr.empty()) throw ConfigError("master_addr must not be empty");
  if (!(timeout_s > 0)) throw ConfigError(str_cat("timeout_s must be > 0 (got ", timeout_s, ")"));
}

DistributedOptions distributed_options_from_env(double timeout_s) {
  DistributedOptions options;
  options.timeout_s = timeout_s;
  const bool has_rank = env_int("RANK", &options.rank);
  const bool has_world = env_int("WORLD_SIZE", &options.world_size);
  if (has_rank != has_world) {
    throw ConfigError(
        "environment variables RANK and WORLD_SIZE must be set together (as torchrun "
        "sets them)");
  }
  env_int("LOCAL_RANK", &options.local_rank);
  if (const char* addr = std::getenv("MASTER_ADDR"); addr != nullptr && *addr != '\0') {
    options.master_addr = addr;
  }
  env_int("MASTER_PORT", &options.master_port);
  if (const char* iface = std::getenv("GLOO_SOCKET_IFNAME"); iface != nullptr) {
    options.interface = iface;
  }
  try {
    options.check();
  } catch (const ConfigError& e) {
    throw ConfigError(str_cat("distributed environment (RANK=", options.rank,
                              ", WORLD_SIZE=", options.world_size,
                              ", MASTER_PORT=", options.master_port, "): ", e.what()));
  }
  if (options.world_size > 1 && !distributed_available()) {
    throw ConfigError(str_cat("WORLD_SIZE=", options.world_size,
                              " but this build has no Gloo backend (install libgloo-dev and "
                              "rebuild)"));
  }
  return options;
}

#ifdef RPR_WITH_GLOO

bool distributed_available() { return true; }

struct ProcessGroup::Impl {
  DistributedOptions options;
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;

  std::string who() const {
    return str_cat("distributed (rank ", options.rank, " of ", options.world_size, ", master ",
                   options.master_addr, ":", options.master_port, ")");
  }

  // Waits for a collective; turns Gloo's and c10d's exceptions into one clear error.
  void wait(const c10::intrusive_ptr<c10d::Work>& work, const char* what) const {
    try {
      work->wait();
    } catch (const std::exception& e) {
      throw DistributedError(
          str_cat(who(), ": ", what,
                  " failed: another rank has died, stopped or is unreachable, or it "
                  "took longer than the timeout (",
                  options.timeout_s, " s): ", message_of(e)));
    }
  }
};

ProcessGroup::ProcessGroup(const DistributedOptions& options) : impl_(std::make_unique<Impl>()) {
  options.check();
  impl_->options = options;
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1000));
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = static_cast<uint16_t>(options.master_port);
    store_options.isServer = options.rank == 0;
    store_options.numWorkers = static_cast<size_t>(options.world_size);
    store_options.waitWorkers = true;
    store_options.timeout = timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(options.master_addr, store_options);

    auto gloo_options = c10d::ProcessGroupGloo::Options::create(timeout);
    if (!options.interface.empty()) {
      gloo_options->devices.push_back(
          c10d::ProcessGroupGloo::createDeviceForInterface(options.interface));
    } else if (is_loopback(options.master_addr)) {
      gloo_options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    } else {
      gloo_options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    }
    gloo_options->threads = 2;
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, options.rank,
                                                               options.world_size, gloo_options);
  } catch (const std::exception& e) {
    throw DistributedError(str_cat(impl_->who(),
                                   ": rendezvous failed (every rank must start "
                                   "within ",
                                   options.timeout_s, " s and reach the master): ", message_of(e)));
  }
}

ProcessGroup::~ProcessGroup() = default;

int ProcessGroup::rank() const { return impl_->options.rank; }
int ProcessGroup::world_size() const { return impl_->options.world_size; }

void ProcessGroup::broadcast(std::vector<torch::Tensor> tensors, int root) {
  c10d::BroadcastOptions options;
  options.rootRank = root;
  for (torch::Tensor& tensor : tensors) {
    // Gloo sends dense row-major buffers; a channels-last weight travels as a contiguous copy.
    std::vector<at::Tensor> one = {tensor.is_contiguous() ? tensor : tensor.contiguous()};
    impl_->wait(impl_->group->broadcast(one, options), "broadcast");
    if (!one[0].is_same(tensor)) tensor.copy_(one[0]);
  }
}

void ProcessGroup::all_reduce_sum(torch::Tensor& tensor) {
  std::vector<at::Tensor> one = {tensor};
  impl_->wait(impl_->group->allreduce(one), "all-reduce");
}

void ProcessGroup::barrier() { impl_->wait(impl_->group->barrier(), "barrier"); }

#else  // !RPR_WITH_GLOO

bool distributed_available() { return false; }

struct ProcessGroup::Impl {
  DistributedOptions options;
};

ProcessGroup::ProcessGroup(const DistributedOptions& options) : impl_(std::make_unique<Impl>()) {
  options.check();
  impl_->options = options;
  if (options.world_size > 1) {
    throw DistributedError(
        "distributed training needs the Gloo backend: install libgloo-dev and "
        "rebuild");
  }
}
ProcessGroup::~ProcessGroup() = default;
int ProcessGroup::rank() const { return impl_->options.rank; }
int ProcessGroup::world_size() const { return impl_->options.world_size; }
void ProcessGroup::broadcast(std::vector<torch::Tensor>, int) {}
void ProcessGroup::all_reduce_sum(torch::Tensor&) {}
void ProcessGroup::barrier() {}

#endif

}  // namespace rpr
