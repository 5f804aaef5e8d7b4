#pragma once
// The tensors of one graph node, said once: what it reads, the regions it writes, and what else
// it touches (scratch). GraphBuilder::add_op derives from it both the node's uses (the memory
// plan's lifetimes) and its check's inputs and outputs, so that a tensor cannot be missing from
// one of them.
#include <string>
#include <vector>

#include "network/graph.h"
#include "network/node_check.h"

namespace pagc {

struct NodeIo {
  std::vector<Graph::TensorId> inputs;   // read; the reference gets them in this order
  std::vector<CheckRegion> outputs;      // written: tensor and region ({t}: all of it)
  std::vector<Graph::TensorId> scratch;  // touched, neither read as input nor checked
};

// Every tensor of `io` once, in order of first mention (inputs, outputs, scratch): an in-place
// node lists its tensor as input and output.
std::vector<Graph::TensorId> node_uses(const NodeIo& io);

// The check of an `op` node over `io` with CPU reference `expected`; without a reference, no
// check (the node is reported unchecked).
NodeCheck node_check(const std::string& op, const NodeIo& io, NodeCheck::Expected expected);

}  // namespace pagc
