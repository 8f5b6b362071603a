#include "data/parquet/metadata.h"

namespace rynn::data::parquet {

using thrift::Reader;
using thrift::Type;

const char* type_name(int32_t t) {
  static const char* names[] = {"BOOLEAN", "INT32", "INT64", "INT96", "FLOAT", "DOUBLE", "BYTE_ARRAY", "FIXED_LEN_BYTE_ARRAY"};
  return (t >= 0 && t < 8) ? names[t] : "group";
}

namespace {

template <class F>
void read_list(Reader& r, Type expect, F&& each) {
  Type e;
  int64_t n;
  r.read_list_header(&e, &n);
  if (e != expect && !(expect == thrift::kI32 && (e == thrift::kI64 || e == thrift::kI16))) r.fail("unexpected list element type");
  for (int64_t i = 0; i < n; ++i) each();
}

SchemaElement read_schema_element(Reader& r) {
  SchemaElement s;
  r.read_struct("SchemaElement", [&](int16_t id, Type t) {
    if (id == 1 && t == thrift::kI32) s.type = r.read_i32();
    else if (id == 2 && t == thrift::kI32) s.type_length = r.read_i32();
    else if (id == 3 && t == thrift::kI32) s.repetition = r.read_i32();
    else if (id == 4 && t == thrift::kBinary) s.name = r.read_binary();
    else if (id == 5 && t == thrift::kI32) s.num_children = r.read_i32();
    else if (id == 6 && t == thrift::kI32) s.converted_type = r.read_i32();
    else if (id == 10 && t == thrift::kStruct) {
      r.read_struct("LogicalType", [&](int16_t lid, Type lt) {
        if (lid == 3) s.logical_list = true;  // LIST
        r.skip(lt);
      });
    } else r.skip(t);
  });
  return s;
}

ColumnMeta read_column_meta(Reader& r) {
  ColumnMeta c;
  r.read_struct("ColumnMetaData", [&](int16_t id, Type t) {
    if (id == 1 && t == thrift::kI32) c.type = r.read_i32();
    else if (id == 3 && t == thrift::kList) read_list(r, thrift::kBinary, [&] { c.path.push_back(r.read_binary()); });
    else if (id == 4 && t == thrift::kI32) c.codec = r.read_i32();
    else if (id == 5 && t == thrift::kI64) c.num_values = r.read_i64();
    else if (id == 6 && t == thrift::kI64) c.total_uncompressed_size = r.read_i64();
    else if (id == 7 && t == thrift::kI64) c.total_compressed_size = r.read_i64();
    else if (id == 9 && t == thrift::kI64) c.data_page_offset = r.read_i64();
    else if (id == 11 && t == thrift::kI64) c.dictionary_page_offset = r.read_i64();
    else r.skip(t);
  });
  return c;
}

RowGroup read_row_group(Reader& r) {
  RowGroup g;
  r.read_struct("RowGroup", [&](int16_t id, Type t) {
    if (id == 1 && t == thrift::kList) {
      read_list(r, thrift::kStruct, [&] {
        bool have = false;
        r.read_struct("ColumnChunk", [&](int16_t cid, Type ct) {
          if (cid == 3 && ct == thrift::kStruct) {
            g.columns.push_back(read_column_meta(r));
            have = true;
          } else r.skip(ct);
        });
        if (!have) r.fail("ColumnChunk without meta_data (external column files are not supported)");
      });
    } else if (id == 2 && t == thrift::kI64) g.total_byte_size = r.read_i64();
    else if (id == 3 && t == thrift::kI64) g.num_rows = r.read_i64();
    else r.skip(t);
  });
  return g;
}

}  // namespace

FileMetaData decode_file_metadata(const uint8_t* data, size_t size, const std::string& where) {
  Reader r(data, size, where);
  FileMetaData m;
  r.read_struct("FileMetaData", [&](int16_t id, Type t) {
    if (id == 1 && t == thrift::kI32) m.version = r.read_i32();
    else if (id == 2 && t == thrift::kList) read_list(r, thrift::kStruct, [&] { m.schema.push_back(read_schema_element(r)); });
    else if (id == 3 && t == thrift::kI64) m.num_rows = r.read_i64();
    else if (id == 4 && t == thrift::kList) read_list(r, thrift::kStruct, [&] { m.row_groups.push_back(read_row_group(r)); });
    else if (id == 6 && t == thrift::kBinary) m.created_by = r.read_binary();
    else r.skip(t);
  });
  return m;
}

PageHeader decode_page_header(const uint8_t* data, size_t size, const std::string& where, size_t* header_size) {
  Reader r(data, size, where);
  PageHeader h;
  r.read_struct("PageHeader", [&](int16_t id, Type t) {
    if (id == 1 && t == thrift::kI32) h.type = r.read_i32();
    else if (id == 2 && t == thrift::kI32) h.uncompressed_size = r.read_i32();
    else if (id == 3 && t == thrift::kI32) h.compressed_size = r.read_i32();
    else if ((id == 5 || id == 7) && t == thrift::kStruct) {
      r.read_struct(id == 5 ? "DataPageHeader" : "DictionaryPageHeader", [&](int16_t fid, Type ft) {
        if (fid == 1 && ft == thrift::kI32) h.num_values = r.read_i32();
        else if (fid == 2 && ft == thrift::kI32) h.encoding = r.read_i32();
        else r.skip(ft);
      });
    } else if (id == 8 && t == thrift::kStruct) {
      r.read_struct("DataPageHeaderV2", [&](int16_t fid, Type ft) {
        if (fid == 1 && ft == thrift::kI32) h.num_values = r.read_i32();
        else if (fid == 2 && ft == thrift::kI32) h.num_nulls = r.read_i32();
        else if (fid == 3 && ft == thrift::kI32) h.num_rows = r.read_i32();
        else if (fid == 4 && ft == thrift::kI32) h.encoding = r.read_i32();
        else if (fid == 5 && ft == thrift::kI32) h.def_levels_length = r.read_i32();
        else if (fid == 6 && ft == thrift::kI32) h.rep_levels_length = r.read_i32();
        else if (fid == 7 && (ft == thrift::kTrue || ft == thrift::kFalse)) h.is_compressed = r.read_bool(ft);
        else r.skip(ft);
      });
    } else r.skip(t);
  });
  *header_size = r.consumed();
  if (h.type < 0) r.fail("PageHeader without a type");
  if (h.compressed_size < 0 || h.uncompressed_size < 0) r.fail("negative page size");
  if (h.num_values < 0) r.fail("negative num_values");
  return h;
}

void encode_file_metadata(const FileMetaData& m, std::vector<uint8_t>* out) {
  thrift::Writer w(out);
  w.begin_struct();
  w.field_i32(1, m.version);
  w.field_list(2, thrift::kStruct, int64_t(m.schema.size()));
  for (const auto& s : m.schema) {
    w.begin_struct();
    if (s.type >= 0) w.field_i32(1, s.type);
    w.field_i32(3, s.repetition);
    w.field_binary(4, s.name);
    if (s.type < 0) w.field_i32(5, s.num_children);
    if (s.converted_type >= 0) w.field_i32(6, s.converted_type);
    if (s.logical_list) {
      w.field_struct(10);
      w.field_struct(3);  // ListType {}
      w.end_struct();
      w.end_struct();
    }
    w.end_struct();
  }
  w.field_i64(3, m.num_rows);
  w.field_list(4, thrift::kStruct, int64_t(m.row_groups.size()));
  for (const auto& g : m.row_groups) {
    w.begin_struct();
    w.field_list(1, thrift::kStruct, int64_t(g.columns.size()));
    for (const auto& c : g.columns) {
      w.begin_struct();                 // ColumnChunk
      w.field_i64(2, c.data_page_offset);  // file_offset
      w.field_struct(3);                // ColumnMetaData
      w.field_i32(1, c.type);
      w.field_list(2, thrift::kI32, 2);
      w.zigzag(kPlain);
      w.zigzag(kRle);
      w.field_list(3, thrift::kBinary, int64_t(c.path.size()));
      for (const auto& p : c.path) w.binary(p);
      w.field_i32(4, c.codec);
      w.field_i64(5, c.num_values);
      w.field_i64(6, c.total_uncompressed_size);
      w.field_i64(7, c.total_compressed_size);
      w.field_i64(9, c.data_page_offset);
      w.end_struct();
      w.end_struct();
    }
    w.field_i64(2, g.total_byte_size);
    w.field_i64(3, g.num_rows);
    w.end_struct();
  }
  w.field_binary(6, m.created_by);
  w.end_struct();
}

void encode_page_header(const PageHeader& h, std::vector<uint8_t>* out) {
  thrift::Writer w(out);
  w.begin_struct();
  w.field_i32(1, h.type);
  w.field_i32(2, h.uncompressed_size);
  w.field_i32(3, h.compressed_size);
  if (h.type == kDataPage) {
    w.field_struct(5);
    w.field_i32(1, h.num_values);
    w.field_i32(2, h.encoding);
    w.field_i32(3, kRle);
    w.field_i32(4, kRle);
    w.end_struct();
  } else {
    w.field_struct(7);
    w.field_i32(1, h.num_values);
    w.field_i32(2, h.encoding);
    w.end_struct();
  }
  w.end_struct();
}

}  // namespace rynn::data::parquet
