#pragma once
// Helpers for tests comparing against tests/fixtures/nn (written by tests/reference/nn_make_fixtures.py).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "core/safetensors.h"
#include "core/tensor.h"

namespace rynn::test {

inline std::string nn_fixture(const std::string& name) { return std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/nn/" + name; }

// Tensors whose name starts with `prefix`, with the prefix removed.
inline std::map<std::string, Tensor> with_prefix(const std::map<std::string, Tensor>& all, const std::string& prefix) {
  std::map<std::string, Tensor> out;
  for (auto& [n, t] : all)
    if (n.rfind(prefix, 0) == 0) out[n.substr(prefix.size())] = t;
  return out;
}

// max |a - b| <= atol + rtol * max|b|, reported with the tensor's name.
inline void expect_close(const Tensor& a, const Tensor& b, double atol, double rtol, const std::string& what) {
  ASSERT_TRUE(a.defined()) << what << ": undefined";
  ASSERT_EQ(a.shape(), b.shape()) << what;
  auto x = a.to_vector(), y = b.to_vector();
  double md = 0, mb = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    md = std::max(md, (double)std::fabs(x[i] - y[i]));
    mb = std::max(mb, (double)std::fabs(y[i]));
  }
  EXPECT_LE(md, atol + rtol * mb) << what << ": max abs diff " << md << " (max |ref| " << mb << ")";
}

}  // namespace rynn::test
