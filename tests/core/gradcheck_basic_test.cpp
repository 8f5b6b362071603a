// Gradient checks for the elementwise, reduction, matmul and geometry ops.
#include "core/ops/elementwise.h"
#include "core/ops/matmul.h"
#include "core/ops/reduce.h"
#include "core/ops/registry.h"
#include "core/ops/shape_ops.h"
#include "core/ops/unary.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

TEST(Gradcheck, EveryOpInTheTableHasACheck) {
  for (size_t i = 0; i < kNumOps; ++i)
    EXPECT_TRUE(checked_ops().count(kOpNames[i])) << "op '" << kOpNames[i] << "' has no gradient check";
}

// A binary op checked on equal shapes, on broadcasting shapes and with non-contiguous inputs.
static void check_binary(const char* name, Tensor (*op)(const Tensor&, const Tensor&), float lo = -1, float hi = 1) {
  Rng rng(7);
  auto f = [op](const V& v) { return op(v[0], v[1]); };
  EXPECT_TRUE(gradcheck(name, f, {rand_leaf({3, 4}, rng, lo, hi), rand_leaf({3, 4}, rng, lo, hi)}));
  EXPECT_TRUE(gradcheck(name, f, {rand_leaf({2, 3, 4}, rng, lo, hi), rand_leaf({4}, rng, lo, hi)}));
  EXPECT_TRUE(gradcheck(name, f, {rand_leaf({2, 1, 4}, rng, lo, hi), rand_leaf({3, 1}, rng, lo, hi)}));
  EXPECT_TRUE(gradcheck(name, f, {non_contiguous(rand_leaf({3, 5}, rng, lo, hi)), rand_leaf({3, 5}, rng, lo, hi)}));
}

GRADCHECK(add) { check_binary("add", add); }
GRADCHECK(sub) { check_binary("sub", sub); }
GRADCHECK(mul) { check_binary("mul", mul); }
GRADCHECK(div) { check_binary("div", div, 0.5f, 2.0f); }

static void check_unary(const char* name, const std::function<Tensor(const Tensor&)>& op, float lo = -2, float hi = 2) {
  Rng rng(11);
  auto f = [op](const V& v) { return op(v[0]); };
  EXPECT_TRUE(gradcheck(name, f, {rand_leaf({4, 5}, rng, lo, hi)}));
  EXPECT_TRUE(gradcheck(name, f, {non_contiguous(rand_leaf({3, 4}, rng, lo, hi))}));
}

GRADCHECK(neg) { check_unary("neg", [](const Tensor& x) { return neg(x); }); }
GRADCHECK(scale) { check_unary("scale", [](const Tensor& x) { return scale(x, -2.5f); }); }
GRADCHECK(add_scalar) { check_unary("add_scalar", [](const Tensor& x) { return add_scalar(x, 3.0f); }); }
GRADCHECK(pow) { check_unary("pow", [](const Tensor& x) { return pow(x, 2.5f); }, 0.5f, 2.0f); }
GRADCHECK(exp) { check_unary("exp", [](const Tensor& x) { return exp(x); }); }
GRADCHECK(log) { check_unary("log", [](const Tensor& x) { return log(x); }, 0.5f, 3.0f); }
GRADCHECK(sqrt) { check_unary("sqrt", [](const Tensor& x) { return sqrt(x); }, 0.5f, 3.0f); }
GRADCHECK(rsqrt) { check_unary("rsqrt", [](const Tensor& x) { return rsqrt(x); }, 0.5f, 3.0f); }
GRADCHECK(abs) { check_unary("abs", [](const Tensor& x) { return abs(x); }); }
GRADCHECK(tanh) { check_unary("tanh", [](const Tensor& x) { return tanh(x); }); }
GRADCHECK(sigmoid) { check_unary("sigmoid", [](const Tensor& x) { return sigmoid(x); }); }
GRADCHECK(relu) { check_unary("relu", [](const Tensor& x) { return relu(x); }); }
GRADCHECK(silu) { check_unary("silu", [](const Tensor& x) { return silu(x); }); }
GRADCHECK(gelu) {
  check_unary("gelu", [](const Tensor& x) { return gelu(x); });
  check_unary("gelu_tanh", [](const Tensor& x) { return gelu(x, true); });
}

GRADCHECK(sum) {
  Rng rng(3);
  EXPECT_TRUE(gradcheck("sum_all", [](const V& v) { return sum(v[0]); }, {rand_leaf({3, 4}, rng)}));
  EXPECT_TRUE(gradcheck("sum_last", [](const V& v) { return sum(v[0], {-1}); }, {rand_leaf({2, 3, 4}, rng)}));
  EXPECT_TRUE(gradcheck("sum_first_keep", [](const V& v) { return sum(v[0], {0}, true); }, {rand_leaf({2, 3, 4}, rng)}));
  EXPECT_TRUE(gradcheck("sum_mid", [](const V& v) { return sum(v[0], {1}); }, {non_contiguous(rand_leaf({2, 3, 4}, rng))}));
}
GRADCHECK(mean) {
  Rng rng(4);
  EXPECT_TRUE(gradcheck("mean", [](const V& v) { return mean(v[0], {0, 2}); }, {rand_leaf({2, 3, 4}, rng)}));
}
GRADCHECK(max) {
  Rng rng(5);
  EXPECT_TRUE(gradcheck("max", [](const V& v) { return max(v[0], 1); }, {rand_leaf({3, 5, 2}, rng)}));
}
GRADCHECK(sum_to) {
  Rng rng(6);
  EXPECT_TRUE(gradcheck("sum_to", [](const V& v) { return sum_to(v[0], {3, 1}); }, {rand_leaf({2, 3, 4}, rng)}));
}

GRADCHECK(matmul) {
  Rng rng(8);
  auto f = [](const V& v) { return matmul(v[0], v[1]); };
  EXPECT_TRUE(gradcheck("matmul2d", f, {rand_leaf({3, 4}, rng), rand_leaf({4, 5}, rng)}));
  EXPECT_TRUE(gradcheck("matmul_batched", f, {rand_leaf({2, 3, 4}, rng), rand_leaf({2, 4, 5}, rng)}));
  EXPECT_TRUE(gradcheck("matmul_shared_b", f, {rand_leaf({2, 3, 4}, rng), rand_leaf({4, 5}, rng)}));
  EXPECT_TRUE(gradcheck("matmul_transposed", f,
                        {non_contiguous(rand_leaf({3, 4}, rng)), non_contiguous(rand_leaf({4, 5}, rng))}));
  EXPECT_TRUE(gradcheck("linear", [](const V& v) { return linear(v[0], v[1], v[2]); },
                        {rand_leaf({2, 3, 4}, rng), rand_leaf({5, 4}, rng), rand_leaf({5}, rng)}));
}

GRADCHECK(contiguous) {
  Rng rng(9);
  EXPECT_TRUE(gradcheck("contiguous", [](const V& v) { return contiguous(v[0]); }, {non_contiguous(rand_leaf({3, 4}, rng))}));
}
GRADCHECK(reshape) {
  Rng rng(10);
  EXPECT_TRUE(gradcheck("reshape", [](const V& v) { return reshape(v[0], {4, -1}); }, {rand_leaf({2, 3, 2}, rng)}));
  EXPECT_TRUE(gradcheck("reshape_nc", [](const V& v) { return reshape(v[0], {-1}); }, {non_contiguous(rand_leaf({3, 4}, rng))}));
}
GRADCHECK(permute) {
  Rng rng(12);
  EXPECT_TRUE(gradcheck("permute", [](const V& v) { return mul(permute(v[0], {2, 0, 1}), v[1]); },
                        {rand_leaf({2, 3, 4}, rng), rand_leaf({4, 2, 3}, rng)}));
}
GRADCHECK(slice) {
  Rng rng(13);
  EXPECT_TRUE(gradcheck("slice", [](const V& v) { return slice(v[0], 1, 1, 3); }, {rand_leaf({2, 4, 3}, rng)}));
  EXPECT_TRUE(gradcheck("slice_nc", [](const V& v) { return slice(v[0], -1, 0, 2); }, {non_contiguous(rand_leaf({3, 4}, rng))}));
}
GRADCHECK(concat) {
  Rng rng(14);
  EXPECT_TRUE(gradcheck("concat", [](const V& v) { return concat({v[0], v[1], v[2]}, 1); },
                        {rand_leaf({2, 1, 3}, rng), rand_leaf({2, 2, 3}, rng), non_contiguous(rand_leaf({2, 3, 3}, rng))}));
}
GRADCHECK(stack) {
  Rng rng(15);
  EXPECT_TRUE(gradcheck("stack", [](const V& v) { return stack({v[0], v[1]}, 1); }, {rand_leaf({2, 3}, rng), rand_leaf({2, 3}, rng)}));
}
GRADCHECK(index_select) {
  Rng rng(16);
  Tensor idx = Tensor::from_i64({2, 0, 2, 1}, {4});  // repeated index: gradients must sum
  EXPECT_TRUE(gradcheck("index_select", [idx](const V& v) { return index_select(v[0], 1, idx); }, {rand_leaf({2, 3, 2}, rng)}));
  Tensor ids = Tensor::from_i64({1, 1, 0, 3, 2, 1}, {2, 3});
  EXPECT_TRUE(gradcheck("embedding", [ids](const V& v) { return embedding(v[0], ids); }, {rand_leaf({4, 5}, rng)}));
}
GRADCHECK(gather) {
  Rng rng(17);
  Tensor idx = Tensor::from_i64({0, 2, 2, 1, 1, 0}, {3, 2});
  EXPECT_TRUE(gradcheck("gather", [idx](const V& v) { return gather(v[0], 1, idx); }, {rand_leaf({3, 3}, rng)}));
}
GRADCHECK(where) {
  Rng rng(18);
  Tensor c = Tensor::from_u8({1, 0, 0, 1, 1, 0}, {2, 3});
  EXPECT_TRUE(gradcheck("where", [c](const V& v) { return where(c, v[0], v[1]); }, {rand_leaf({2, 3}, rng), rand_leaf({2, 3}, rng)}));
}
GRADCHECK(masked_fill) {
  Rng rng(19);
  Tensor m = Tensor::from_u8({1, 0, 1}, {3});
  EXPECT_TRUE(gradcheck("masked_fill", [m](const V& v) { return masked_fill(v[0], m, -5.0f); }, {rand_leaf({2, 3}, rng)}));
}
