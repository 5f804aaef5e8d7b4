// pagc-portability: the op against its CPU reference, on every device configuration
#include <gtest/gtest.h>

#include "ops/channel_copy.h"
#include "test_support.h"

using namespace pagc;
using ops::ChannelCopy;

TEST(ChannelCopy, CopyAndAddIntoSlicesBitExact) {
  auto& ctx = test::context();
  for (bool add : {false, true}) {
    ChannelCopy::Params p;
    p.rows = 1001;
    p.channels = 24;
    p.a = {40, 7};
    p.b = {24, 0};
    p.dst = {64, 32};
    p.add = add;
    auto av = test::random_vector(p.rows * 40, 1), bv = test::random_vector(p.rows * 24, 2);
    auto dv = test::random_vector(p.rows * 64, 3);
    Tensor a = test::tensor_from({p.rows, 40}, av), b = test::tensor_from({p.rows, 24}, bv);
    Tensor d = test::tensor_from({p.rows, 64}, dv);
    ChannelCopy op(ctx, p);
    Recording rec(ctx);
    op.record(rec, a, &b, d);
    rec.submit();
    std::vector<float> ref = dv;  // untouched channels keep their values
    ChannelCopy::reference(p, av, &bv, ref);
    EXPECT_EQ(download(ctx, d), ref) << "add=" << add;
    for (auto t : {a, b, d}) test::release(t);
  }
}

TEST(ChannelCopy, SliceOutsideRowIsAClearError) {
  ChannelCopy::Params p;
  p.rows = 4;
  p.channels = 8;
  p.dst = {10, 4};
  try {
    ChannelCopy op(test::context(), p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("slice [4, +8) exceeds row stride 10"), std::string::npos) << e.what();
  }
}
