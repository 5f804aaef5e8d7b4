// Check mode (network/check_run.h): every node of the model's graph run alone beside its CPU
// reference. On the tiny golden model every node (the network's and PA-BDR's) passes and none is
// unchecked; a weight corrupted on the device after prepare() is reported as the first failing
// node, by name; the comparison's region and bit-exact "untouched outside" rules on a hand-built
// graph.
// pagc-sanitize: every op's CPU reference
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "ops/channel_copy.h"
#include "network/check_run.h"
#include "api/model_input.h"
#include "panorama/image_input.h"
#include "network/pagcnet_runtime.h"
#include "test_support.h"

using namespace pagc;

namespace {

std::string tiny_dir() { return test::source_dir() + "/tests/data/golden_tiny"; }

std::unique_ptr<PagcnetRuntime> tiny_model(bool keep_stages) {
  auto model = PagcnetRuntime::from_file(test::context(), tiny_dir() + "/weights.safetensors");
  ModelOptions o;  // fusion on (raw): the PA-BDR node is in the graph too
  o.keep_stages = keep_stages;
  model->prepare(0, o);
  return model;
}

std::vector<float> tiny_input(const PagcnetRuntime& model) {
  return normalise_rgb(load_panorama(tiny_dir() + "/image.png"), model.config().input_norm);
}

void print_report(const CheckReport& r) {
  std::printf("%s\n", r.summary().c_str());
  if (std::getenv("PAGC_CHECK_TABLE")) std::printf("%s", r.table().c_str());
}

// The q_proj of encoder stage 1's first block: a GEMM node of its own, weight used nowhere else.
const char* kVictim = "encoderlayer_1.blocks.0.dattn.q_proj";

void corrupt_victim(PagcnetRuntime& model) {
  const std::string name = std::string(kVictim) + ".weight";
  std::vector<float> w = model.host_weights().get(name).data;
  w[5] += 0.25f;  // one element of a [C, C] weight
  upload(test::context(), model.device_weights().get(name), w);
}

}  // namespace

TEST(CheckMode, TinyModelEveryNodeMatchesItsReference) {
  auto model = tiny_model(false);
  const std::vector<float> input = tiny_input(*model);
  const NetworkOutputs plain = model->run(input);

  CheckOptions all;
  all.stop_at_first_failure = false;
  NetworkOutputs out;
  const CheckReport r = model->run_checked(input, all, &out);
  print_report(r);
  const size_t nodes = model->graph().graph.node_count();
  EXPECT_EQ(r.graph_nodes, nodes);
  EXPECT_EQ(r.nodes.size(), nodes);
  EXPECT_TRUE(r.unchecked.empty()) << r.unchecked.size() << " unchecked, e.g. " << r.unchecked.at(0);
  EXPECT_EQ(r.checked, nodes);
  EXPECT_EQ(r.checked, 145u);  // the tiny config's graph: 144 network nodes and pa_bdr, as observed
  EXPECT_EQ(r.failed, 0u) << r.failure_message();
  EXPECT_EQ(r.passed, nodes);
  EXPECT_FALSE(r.stopped_early);
  for (const NodeCheckResult& n : r.nodes) {
    EXPECT_EQ(n.changed_outside, 0) << n.name;
    EXPECT_LE(n.rel_l2, n.tolerance) << n.name;
  }
  // Node by node gives the one-command-buffer results bit for bit (same kernels, same inputs).
  EXPECT_EQ(out.depth, plain.depth);
  EXPECT_EQ(out.layout, plain.layout);
  EXPECT_EQ(out.seg_bg, plain.seg_bg);
  EXPECT_EQ(out.pose, plain.pose);
  ASSERT_TRUE(out.fusion && plain.fusion);
  EXPECT_EQ(out.fusion->fused_depth, plain.fusion->fused_depth);
}

TEST(CheckMode, TinyModelWithStageSnapshotsHasNoUncheckedNode) {
  // keep_stages adds the PSA/LeFF residual adds and the snapshot copies (channel slices).
  auto model = tiny_model(true);
  CheckOptions all;
  all.stop_at_first_failure = false;
  const CheckReport r = model->run_checked(tiny_input(*model), all);
  print_report(r);
  EXPECT_TRUE(r.unchecked.empty()) << r.unchecked.size() << " unchecked, e.g. " << r.unchecked.at(0);
  EXPECT_EQ(r.checked, model->graph().graph.node_count());
  EXPECT_EQ(r.failed, 0u) << r.failure_message();
  const auto ops = r.worst_by_op();
  EXPECT_TRUE(ops.count("channel_add") && ops.count("channel_copy"));
}

TEST(CheckMode, CorruptedDeviceWeightIsTheFirstFailingNode) {
  auto model = tiny_model(false);
  corrupt_victim(*model);
  const CheckReport r = model->run_checked(tiny_input(*model));
  print_report(r);
  ASSERT_EQ(r.failed, 1u);
  ASSERT_GE(r.first_failure, 0);
  const NodeCheckResult& f = r.nodes.at(r.first_failure);
  EXPECT_EQ(f.name, kVictim);
  EXPECT_EQ(f.op, "gemm");
  EXPECT_EQ(f.tensor, "encoderlayer_1.blocks.0.q");
  EXPECT_GT(f.rel_l2, 1e3 * f.tolerance);  // 0.25 on one weight of a small GEMM: far above 1e-5
  EXPECT_EQ(f.worst_coords.back(), ']');
  EXPECT_NE(r.failure_message().find(kVictim), std::string::npos);
  EXPECT_TRUE(r.stopped_early);
  for (int i = 0; i < r.first_failure; ++i) EXPECT_EQ(r.nodes[i].status, NodeCheckResult::Status::Passed);
  EXPECT_EQ(r.nodes.size(), static_cast<size_t>(r.first_failure) + 1);

  // $PAGC_CHECK=1 makes run() check and throw; $PAGC_CHECK_ONLY narrows it to one block.
  setenv("PAGC_CHECK", "1", 1);
  setenv("PAGC_CHECK_ONLY", "encoderlayer_1.blocks.0.", 1);
  std::string message;
  try {
    model->run(tiny_input(*model));
  } catch (const Error& e) {
    message = e.what();
  }
  unsetenv("PAGC_CHECK");
  unsetenv("PAGC_CHECK_ONLY");
  EXPECT_NE(message.find(std::string("'") + kVictim + "' (gemm)"), std::string::npos) << message;
}

// A two-tensor graph with one ChannelCopy node writing channels [2, 5) of 8 per row: a region that
// leaves out a written channel, and a reference that is wrong in one element, are both caught.
TEST(CheckMode, RegionAndUntouchedRulesOnAHandBuiltGraph) {
  Context& ctx = test::context();
  Graph g;
  const int64_t rows = 16;
  const Graph::TensorId src = g.add_tensor("src", {rows, 3}), dst = g.add_tensor("dst", {rows, 8});
  g.mark_input(src);
  g.keep(dst);
  ops::ChannelCopy::Params p;
  p.rows = rows;
  p.channels = 3;
  p.dst = {8, 2};
  ops::ChannelCopy op(ctx, p);
  NodeCheck check;
  check.op = "channel_copy";
  check.inputs = {src};
  check.outputs = {{dst, 8, 2, 3, rows}};
  check.expected = [p](const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
    ops::ChannelCopy::reference(p, in[0], nullptr, out[0]);
  };
  g.add_node("copy", {src, dst}, [&g, op, src, dst](Recording& rec) {
    op.record(rec, g.tensor(src), nullptr, g.tensor(dst), "copy");
  }, check);
  Arena arena(ctx, "check_test", 1 << 20);
  g.allocate(arena);
  upload(ctx, g.tensor(src), test::random_vector(rows * 3, 7));
  upload(ctx, g.tensor(dst), std::vector<float>(rows * 8, -1.0f));

  CheckReport r = check_graph(ctx, g);
  EXPECT_EQ(r.passed, 1u) << r.failure_message();
  EXPECT_EQ(r.nodes.at(0).rel_l2, 0.0);  // a copy is exact

  NodeCheck narrow = check;  // claims only channels [2, 4): the node's writes to channel 4 show
  narrow.outputs = {{dst, 8, 2, 2, rows}};
  narrow.expected = [p](const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
    ops::ChannelCopy::reference(p, in[0], nullptr, out[0]);
  };
  g.set_check(0, narrow);
  upload(ctx, g.tensor(dst), std::vector<float>(rows * 8, -1.0f));
  r = check_graph(ctx, g);
  ASSERT_EQ(r.failed, 1u);
  EXPECT_EQ(r.nodes.at(0).changed_outside, rows);
  EXPECT_EQ(r.nodes.at(0).first_changed_outside, 4);

  NodeCheck wrong = check;  // a reference off by 1 in element [3, 1] of the slice
  wrong.expected = [p](const NodeCheck::Buffers& in, NodeCheck::Buffers& out) {
    ops::ChannelCopy::reference(p, in[0], nullptr, out[0]);
    out[0][3 * 8 + 2 + 1] += 1.0f;
  };
  g.set_check(0, wrong);
  r = check_graph(ctx, g);
  ASSERT_EQ(r.failed, 1u);
  const NodeCheckResult& f = r.nodes.at(0);
  EXPECT_EQ(f.worst_index, 3 * 8 + 3);
  EXPECT_EQ(f.worst_coords, "[3,3]");
  EXPECT_FLOAT_EQ(f.expected - f.got, 1.0f);
  EXPECT_EQ(f.changed_outside, 0);
  g.release(arena);
}

// prepare() frees the host copy of the weights (ModelOptions::keep_host_weights off); check mode
// and a second prepare() read them again from the file, and nothing else changes.
TEST(CheckMode, HostWeightsAreFreedAfterPrepareAndReadAgain) {
  if (check_level_from_env() > 0) GTEST_SKIP() << "PAGC_CHECK is set: the host weights are kept for it";
  auto model = tiny_model(false);
  EXPECT_FALSE(model->host_weights_resident());
  const std::vector<float> input = tiny_input(*model);
  const NetworkOutputs before = model->run(input);
  const CheckReport report = model->run_checked(input);
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_TRUE(model->host_weights_resident());
  model->prepare();
  EXPECT_FALSE(model->host_weights_resident());
  const NetworkOutputs after = model->run(input);
  ASSERT_EQ(after.depth.size(), before.depth.size());
  EXPECT_EQ(after.depth, before.depth);  // the same weights, the same commands: bit for bit
  ModelOptions keep;
  keep.keep_host_weights = true;
  model->prepare(0, keep);
  EXPECT_TRUE(model->host_weights_resident());
}
