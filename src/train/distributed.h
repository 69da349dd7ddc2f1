#pragma once
// Distributed data-parallel plumbing on torch.distributed's c10d (SPEC section 5): processes
// are started the way torchrun starts them, each with the environment variables
//   RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT (LOCAL_RANK optional),
// meet through a c10d::TCPStore served by rank 0 at MASTER_ADDR:MASTER_PORT, and communicate
// through a c10d::ProcessGroupGloo (CPU tensors; a CUDA build of libtorch would use NCCL).
// Every collective waits at most `timeout_s`: a rank that dies makes the others fail with a
// DistributedError (Gloo notices a closed connection at once; the timeout bounds the rest)
// instead of hanging.
//
// The Gloo device binds the address that reaches the master: 127.0.0.1 for a loopback
// MASTER_ADDR (tools/launch_local.sh), the interface named by GLOO_SOCKET_IFNAME when set, or
// this host's name otherwise.

#include <torch/torch.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rpr {

// A collective or the rendezvous failed: a peer died, timed out or is unreachable.
class DistributedError : public std::runtime_error {
 public:
  explicit DistributedError(const std::string& message) : std::runtime_error(message) {}
};

struct DistributedOptions {
  int rank = 0;                           // this process, in [0, world_size)
  int world_size = 1;                     // processes in the group, >= 1
  int local_rank = 0;                     // rank on this machine (informational on CPU)
  std::string master_addr = "127.0.0.1";  // host of rank 0's TCPStore
  int master_port = 29500;                // its port, in [1, 65535]
  std::string interface;                  // Gloo network interface (GLOO_SOCKET_IFNAME); empty:
                                          // see the header comment
  double timeout_s = 300.0;               // rendezvous and collective timeout, > 0

  bool enabled() const { return world_size > 1; }
  void check() const;  // throws ConfigError naming the field
};

// torchrun's variables (all unset: a single process). Throws ConfigError naming the variable
// when one is malformed, or when RANK / WORLD_SIZE are set without the other.
DistributedOptions distributed_options_from_env(double timeout_s = 300.0);

// One process group. All calls are collective: every rank must make them in the same order.
class ProcessGroup {
 public:
  // Rendezvous; throws DistributedError naming the master address when it fails or times out.
  explicit ProcessGroup(const DistributedOptions& options);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const;
  int world_size() const;

  // Copies root's values into every rank's tensors, in place.
  void broadcast(std::vector<torch::Tensor> tensors, int root = 0);
  // Replaces `tensor` (contiguous, CPU) by its element-wise sum over the ranks, in place.
  void all_reduce_sum(torch::Tensor& tensor);
  void barrier();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// True when this build has the Gloo backend (libgloo-dev headers were found).
bool distributed_available();

}  // namespace rpr
