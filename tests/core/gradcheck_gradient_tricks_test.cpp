// straight_through: forward value of `hard`, gradient to `soft` unchanged.
#include "core/ops/elementwise.h"
#include "core/ops/gradient_tricks.h"
#include "core/ops/reduce.h"
#include "core/ops/unary.h"
#include "tests/core/gradcheck.h"

using namespace rynn;
using namespace rynn::test;
using V = std::vector<Tensor>;

GRADCHECK(straight_through) {
  Rng rng(91);
  // Forward value is `hard`; the gradient reaching `soft` is exactly the incoming one.
  Tensor hard = Tensor::uniform({3, 4}, rng, -1, 1);
  auto f = [hard](const V& v) { return straight_through(v[0], hard); };
  Tensor soft = rand_leaf({3, 4}, rng);
  Tensor out = f({soft});
  EXPECT_EQ(out.to_vector(), hard.to_vector());
  Tensor R = Tensor::uniform({3, 4}, rng, -1, 1);
  sum(mul(out, R)).backward();
  EXPECT_EQ(soft.grad().to_vector(), R.to_vector());
  // Finite differences agree when hard is the detached value of soft itself: straight_through(tanh(x),
  // tanh(x).detach()) must then have tanh's gradient, flowing through to what produced soft.
  EXPECT_TRUE(gradcheck("straight_through_chain",
                        [](const V& v) { return add(straight_through(tanh(v[0]), tanh(v[0]).detach()), v[1]); },
                        {rand_leaf({2, 3}, rng), rand_leaf({2, 3}, rng)}));
}
