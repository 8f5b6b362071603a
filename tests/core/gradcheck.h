#pragma once
// Finite-difference gradient checks. GRADCHECK(op) { ... } defines a gtest for `op` and registers the name,
// so that Gradcheck.EveryOpInTheTableHasACheck fails when an op of core/ops/registry.h has no check.
#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/tensor.h"

namespace rynn::test {

std::set<std::string>& checked_ops();
struct RegisterCheck {
  explicit RegisterCheck(const char* op) { checked_ops().insert(op); }
};

// Same values as t, but stored transposed in its last two dims (a non-contiguous view); rank >= 2.
Tensor non_contiguous(const Tensor& t);

struct GradcheckOptions {
  double eps = 1e-2;   // central difference step (inputs are f32; the loss is summed in double)
  double atol = 1e-3;
  double rtol = 1e-2;
};

// f(inputs) -> output. Checks d(sum(out * R))/d(input) for every input that requires a gradient, against
// central differences. Returns false (and reports with ADD_FAILURE) on mismatch.
bool gradcheck(const std::string& name, const std::function<Tensor(const std::vector<Tensor>&)>& f,
               std::vector<Tensor> inputs, GradcheckOptions opt = {});

// Random f32 leaf requiring a gradient.
Tensor rand_leaf(const Shape& s, Rng& rng, float lo = -1.0f, float hi = 1.0f);

}  // namespace rynn::test

#define GRADCHECK(op)                                                     \
  static ::rynn::test::RegisterCheck rynn_gradcheck_reg_##op(#op);        \
  TEST(Gradcheck, op)
