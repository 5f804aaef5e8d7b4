#include "network/node_io.h"

#include <algorithm>

namespace pagc {

std::vector<Graph::TensorId> node_uses(const NodeIo& io) {
  std::vector<Graph::TensorId> uses;
  auto use = [&](Graph::TensorId id) {
    if (std::find(uses.begin(), uses.end(), id) == uses.end()) uses.push_back(id);
  };
  for (Graph::TensorId id : io.inputs) use(id);
  for (const CheckRegion& r : io.outputs) use(r.tensor);
  for (Graph::TensorId id : io.scratch) use(id);
  return uses;
}

NodeCheck node_check(const std::string& op, const NodeIo& io, NodeCheck::Expected expected) {
  NodeCheck check;
  if (!expected) return check;
  check.op = op;
  check.inputs = io.inputs;
  check.outputs = io.outputs;
  check.expected = std::move(expected);
  return check;
}

}  // namespace pagc
