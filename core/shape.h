#pragma once
// Shapes and strides: row-major, dimension 0 outermost.
#include <cstdint>
#include <string>
#include <vector>

namespace rynn {

using Shape = std::vector<int64_t>;

int64_t numel(const Shape& s);
Shape contiguous_strides(const Shape& s);
std::string to_string(const Shape& s);
// Numpy broadcasting of two shapes; throws InternalError naming `op` and both shapes when they do not broadcast.
Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op);
// Normalise a possibly negative dimension index for a tensor of rank `rank`.
int64_t wrap_dim(int64_t d, int64_t rank, const char* op);

}  // namespace rynn
