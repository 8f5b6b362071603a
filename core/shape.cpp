#include "core/shape.h"

#include <sstream>

#include "core/check.h"

namespace rynn {

int64_t numel(const Shape& s) {
  int64_t n = 1;
  for (auto d : s) n *= d;
  return n;
}

Shape contiguous_strides(const Shape& s) {
  Shape st(s.size());
  int64_t acc = 1;
  for (int64_t i = (int64_t)s.size() - 1; i >= 0; --i) {
    st[i] = acc;
    acc *= s[i];
  }
  return st;
}

std::string to_string(const Shape& s) {
  std::ostringstream os;
  os << "(";
  for (size_t i = 0; i < s.size(); ++i) os << (i ? "," : "") << s[i];
  os << ")";
  return os.str();
}

Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op) {
  size_t n = std::max(a.size(), b.size());
  Shape out(n);
  for (size_t i = 0; i < n; ++i) {
    int64_t da = i < n - a.size() ? 1 : a[i - (n - a.size())];
    int64_t db = i < n - b.size() ? 1 : b[i - (n - b.size())];
    RYNN_CHECK(da == db || da == 1 || db == 1)
        << op << ": shapes " << to_string(a) << " and " << to_string(b) << " do not broadcast";
    out[i] = da == 1 ? db : da;
  }
  return out;
}

int64_t wrap_dim(int64_t d, int64_t rank, const char* op) {
  int64_t w = d < 0 ? d + rank : d;
  RYNN_CHECK(w >= 0 && w < std::max<int64_t>(rank, 1)) << op << ": dim " << d << " out of range for rank " << rank;
  return w;
}

}  // namespace rynn
