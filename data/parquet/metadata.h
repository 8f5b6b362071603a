#pragma once
// Parquet footer and page-header structures (the fields rynn uses), decoded from / encoded to the Thrift
// compact protocol. Field numbers follow parquet-format's parquet.thrift.
#include <cstdint>
#include <string>
#include <vector>

#include "data/parquet/thrift_compact.h"

namespace rynn::data::parquet {

enum PhysicalType : int32_t { kBoolean = 0, kInt32 = 1, kInt64 = 2, kInt96 = 3, kFloat = 4, kDouble = 5, kByteArray = 6, kFixedLenByteArray = 7 };
enum Repetition : int32_t { kRequired = 0, kOptional = 1, kRepeated = 2 };
enum Codec : int32_t { kUncompressed = 0, kSnappy = 1, kGzip = 2, kLzo = 3, kBrotli = 4, kLz4 = 5, kZstd = 6, kLz4Raw = 7 };
enum Encoding : int32_t { kPlain = 0, kPlainDictionary = 2, kRle = 3, kBitPacked = 4, kDeltaBinaryPacked = 5,
                          kDeltaLengthByteArray = 6, kDeltaByteArray = 7, kRleDictionary = 8, kByteStreamSplit = 9 };
enum PageType : int32_t { kDataPage = 0, kIndexPage = 1, kDictionaryPage = 2, kDataPageV2 = 3 };

const char* type_name(int32_t physical_type);

struct SchemaElement {
  int32_t type = -1;  // -1: a group
  int32_t type_length = 0;
  int32_t repetition = kRequired;
  std::string name;
  int32_t num_children = 0;
  int32_t converted_type = -1;
  bool logical_list = false;  // logicalType LIST
};

struct ColumnMeta {
  int32_t type = 0;
  std::vector<std::string> path;
  int32_t codec = 0;
  int64_t num_values = 0;
  int64_t total_uncompressed_size = 0;
  int64_t total_compressed_size = 0;
  int64_t data_page_offset = -1;
  int64_t dictionary_page_offset = -1;
};

struct RowGroup {
  std::vector<ColumnMeta> columns;
  int64_t total_byte_size = 0;
  int64_t num_rows = 0;
};

struct FileMetaData {
  int32_t version = 1;
  std::vector<SchemaElement> schema;  // depth-first, root first
  int64_t num_rows = 0;
  std::vector<RowGroup> row_groups;
  std::string created_by;
};

struct PageHeader {
  int32_t type = -1;
  int32_t uncompressed_size = 0;
  int32_t compressed_size = 0;
  int32_t num_values = 0;
  int32_t encoding = 0;
  // v2 only
  int32_t num_nulls = 0, num_rows = 0;
  int32_t def_levels_length = 0, rep_levels_length = 0;
  bool is_compressed = true;
};

FileMetaData decode_file_metadata(const uint8_t* data, size_t size, const std::string& where);
// Returns the header; *header_size gets its encoded length.
PageHeader decode_page_header(const uint8_t* data, size_t size, const std::string& where, size_t* header_size);

void encode_file_metadata(const FileMetaData& m, std::vector<uint8_t>* out);
// Data page v1 (PLAIN values, RLE levels) or dictionary page.
void encode_page_header(const PageHeader& h, std::vector<uint8_t>* out);

}  // namespace rynn::data::parquet
