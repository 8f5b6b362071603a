#pragma once
// The one table of differentiable ops. Adding an op: add it here, write forward and backward side by side in
// its family file, and add its gradient check to tests/core/gradcheck_test.cpp (the test walks this table and
// fails for any op without a check). The static_assert keeps the name table in step with the enum.
#include <cstddef>

namespace rynn {

#define RYNN_OP_LIST(X)                                                                              \
  X(add) X(sub) X(mul) X(div) X(neg) X(scale) X(add_scalar) X(pow)                                   \
  X(exp) X(log) X(sqrt) X(rsqrt) X(abs) X(tanh) X(sigmoid) X(relu) X(silu) X(gelu)                   \
  X(sum) X(mean) X(max) X(sum_to)                                                                    \
  X(matmul)                                                                                          \
  X(contiguous) X(reshape) X(permute) X(slice) X(concat) X(stack) X(index_select) X(gather)          \
  X(where) X(masked_fill)                                                                            \
  X(softmax) X(log_softmax) X(cross_entropy) X(l1_loss) X(mse_loss)                                  \
  X(rms_norm) X(layer_norm) X(group_norm) X(rope) X(attention) X(conv2d) X(upsample_nearest) X(dropout) \
  X(straight_through)

enum class OpId : int {
#define RYNN_OP_ENUM(name) name,
  RYNN_OP_LIST(RYNN_OP_ENUM)
#undef RYNN_OP_ENUM
      kCount
};

inline constexpr const char* kOpNames[] = {
#define RYNN_OP_NAME(name) #name,
    RYNN_OP_LIST(RYNN_OP_NAME)
#undef RYNN_OP_NAME
};
static_assert(sizeof(kOpNames) / sizeof(kOpNames[0]) == static_cast<size_t>(OpId::kCount),
              "kOpNames and OpId disagree: did you add an op to one table only?");

inline constexpr size_t kNumOps = static_cast<size_t>(OpId::kCount);

}  // namespace rynn
