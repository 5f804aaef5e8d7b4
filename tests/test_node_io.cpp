// NodeIo (network/node_io.h): a node's tensors said once give both its uses (memory plan) and
// its check's inputs and output regions; the derived check is one the Graph accepts.
#include <gtest/gtest.h>

#include "network/graph.h"
#include "network/node_io.h"

using namespace pagc;

namespace {

void copy_all(const NodeCheck::Buffers& in, NodeCheck::Buffers& out) { out[0] = in[0]; }

}  // namespace

TEST(NodeIo, UsesAreEveryTensorOnceInOrderOfFirstMention) {
  NodeIo io{{3, 1}, {{4, 8, 2, 3, 5}, {1}}, {7}};  // 1 is read and written (in place)
  EXPECT_EQ(node_uses(io), (std::vector<Graph::TensorId>{3, 1, 4, 7}));
}

TEST(NodeIo, CheckTakesTheInputsAndRegionsAsGiven) {
  const NodeIo io{{0, 2}, {{1, 8, 2, 3, 5}}, {3}};
  const NodeCheck c = node_check("channel_add", io, copy_all);
  ASSERT_TRUE(c.defined());
  EXPECT_EQ(c.op, "channel_add");
  EXPECT_EQ(c.inputs, io.inputs);
  ASSERT_EQ(c.outputs.size(), 1u);
  EXPECT_EQ(c.outputs[0].tensor, 1);
  EXPECT_EQ(c.outputs[0].ld, 8);
  EXPECT_EQ(c.outputs[0].offset, 2);
  EXPECT_EQ(c.outputs[0].channels, 3);
  EXPECT_EQ(c.outputs[0].rows, 5);
  EXPECT_EQ(c.tolerance, NodeCheck{}.tolerance);
}

TEST(NodeIo, WithoutAReferenceTheNodeIsUnchecked) {
  const NodeCheck c = node_check("gemm", {{0}, {{1}}}, {});
  EXPECT_FALSE(c.defined());
  EXPECT_TRUE(c.op.empty() && c.inputs.empty() && c.outputs.empty());
}

TEST(NodeIo, TheGraphAcceptsTheDerivedUsesAndCheck) {
  Graph g;
  const Graph::TensorId src = g.add_tensor("src", {5, 8}), dst = g.add_tensor("dst", {5, 8});
  const Graph::TensorId scratch = g.add_tensor("scratch", {16});
  const NodeIo io{{src}, {{dst, 8, 2, 3, 5}}, {scratch}};
  g.add_node("copy", node_uses(io), [](Recording&) {}, node_check("channel_copy", io, copy_all));
  ASSERT_EQ(g.node_count(), 1u);
  EXPECT_EQ(g.node_uses(0), (std::vector<Graph::TensorId>{src, dst, scratch}));
  EXPECT_EQ(g.node_check(0).op, "channel_copy");
}
