#pragma once
// Parquet reader (no Arrow): footer and page headers through thrift_compact, pages decoded here.
// Supports: INT32/INT64/BOOLEAN/FLOAT/DOUBLE/BYTE_ARRAY/FIXED_LEN_BYTE_ARRAY leaves; flat columns and one level of
// LIST (repetition level <= 1); data page v1 and v2; PLAIN, PLAIN_DICTIONARY, RLE_DICTIONARY,
// DELTA_BINARY_PACKED, DELTA_LENGTH_BYTE_ARRAY, BYTE_STREAM_SPLIT; UNCOMPRESSED, SNAPPY, ZSTD; any number of
// row groups. Only the footer is kept in memory; column chunks are read from disk on request, so a caller can
// walk a large file row group by row group. Malformed input throws rynn::Error "<file>: <column>: <what>".
#include <cstdint>
#include <string>
#include <vector>

#include "data/parquet/metadata.h"

namespace rynn::data::parquet {

// One leaf column's values for a range of rows.
struct Column {
  std::string name;       // top-level field name ("action", "observation.state", "episode_index")
  int32_t type = 0;       // PhysicalType
  bool is_list = false;   // LIST<...>: row r holds values [offsets[r], offsets[r+1])
  std::vector<int64_t> ints;       // INT32 / INT64 / BOOLEAN values
  std::vector<double> reals;       // FLOAT / DOUBLE values (float32 is exact in double)
  std::vector<std::string> strs;   // BYTE_ARRAY / FIXED_LEN_BYTE_ARRAY values
  std::vector<int64_t> offsets;    // list columns: rows + 1 entries
  std::vector<uint8_t> null_row;   // flat columns: 1 where the row's value is null
  int64_t rows = 0;
  bool is_int() const { return type == kInt32 || type == kInt64 || type == kBoolean; }
  bool is_real() const { return type == kFloat || type == kDouble; }
  size_t num_values() const { return is_int() ? ints.size() : is_real() ? reals.size() : strs.size(); }
  double number(size_t i) const { return is_int() ? double(ints[i]) : reals[i]; }
};

struct LeafInfo {
  std::vector<std::string> path;
  std::string name;  // path[0]
  int32_t type = 0, type_length = 0;
  int max_def = 0, max_rep = 0;
  int list_def = 0;  // definition level at which a list has an element (the repeated node's level)
};

class ParquetFile {
 public:
  explicit ParquetFile(const std::string& path);
  // A file already in memory (fuzzing, tests); `name` stands for the path in error messages.
  static ParquetFile from_memory(std::vector<uint8_t> bytes, const std::string& name);
  const std::string& path() const { return path_; }
  int64_t num_rows() const { return meta_.num_rows; }
  int num_row_groups() const { return int(meta_.row_groups.size()); }
  int64_t row_group_rows(int g) const { return meta_.row_groups.at(g).num_rows; }
  const std::vector<LeafInfo>& leaves() const { return leaves_; }
  bool has_column(const std::string& name) const { return find(name) >= 0; }
  // All rows (row_group = -1) or one row group.
  Column read(const std::string& name, int row_group = -1) const;

  // Typed helpers; they check the column's kind and throw naming the file and column.
  std::vector<int64_t> read_ints(const std::string& name, int row_group = -1) const;
  std::vector<double> read_reals(const std::string& name, int row_group = -1) const;  // ints converted
  std::vector<std::string> read_strings(const std::string& name, int row_group = -1) const;
  // LIST<float/double> with the same length `width` in every row (0: take it from the data): (rows, width).
  std::vector<float> read_float_rows(const std::string& name, int* width, int row_group = -1) const;

 private:
  int find(const std::string& name) const;
  ParquetFile() = default;
  void init();
  std::vector<uint8_t> bytes(int64_t offset, int64_t size) const;
  void read_chunk(int leaf, int row_group, Column* out) const;
  std::string path_;
  std::vector<uint8_t> memory_;  // whole file when opened with from_memory
  bool in_memory_ = false;
  int64_t file_size_ = 0;
  FileMetaData meta_;
  std::vector<LeafInfo> leaves_;
};

}  // namespace rynn::data::parquet
