#pragma once
// Minimal parquet writer for LeRobot episode files: REQUIRED flat columns (INT64, FLOAT, DOUBLE, UTF8 strings)
// and LIST<FLOAT> columns (optional list, repeated group "list", required "element"), PLAIN values, RLE levels,
// data page v1, one page per column chunk, SNAPPY, `row_group_rows` rows per row group.
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::data::parquet {

struct WriteColumn {
  enum Kind { kInt64, kFloat, kDouble, kString, kFloatList };
  std::string name;
  Kind kind = kInt64;
  std::vector<int64_t> ints;       // kInt64: (rows)
  std::vector<double> reals;       // kFloat / kDouble: (rows); kFloatList: (rows, width)
  std::vector<std::string> strs;   // kString: (rows)
  int width = 0;                   // kFloatList: values per row
};

// Writes `path` (not atomically: callers write into a temporary directory). row_group_rows 0: one row group.
void write_parquet(const std::string& path, const std::vector<WriteColumn>& cols, int64_t rows, int64_t row_group_rows = 0);

}  // namespace rynn::data::parquet
