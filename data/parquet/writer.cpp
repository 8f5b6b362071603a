#include "data/parquet/writer.h"

#include <cstring>
#include <fstream>

#include "core/check.h"
#include "data/parquet/encoding.h"
#include "data/parquet/metadata.h"

namespace rynn::data::parquet {

namespace {

template <class T>
void put(std::vector<uint8_t>* out, T v) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out->insert(out->end(), b, b + sizeof(T));
}

void put_levels(std::vector<uint8_t>* out, const std::vector<uint32_t>& levels, int max_level) {
  std::vector<uint8_t> enc;
  encode_rle_hybrid(levels, bit_width_of(uint32_t(max_level)), &enc);
  put<uint32_t>(out, uint32_t(enc.size()));
  out->insert(out->end(), enc.begin(), enc.end());
}

int32_t physical(WriteColumn::Kind k) {
  switch (k) {
    case WriteColumn::kInt64: return kInt64;
    case WriteColumn::kFloat:
    case WriteColumn::kFloatList: return kFloat;
    case WriteColumn::kDouble: return kDouble;
    case WriteColumn::kString: return kByteArray;
  }
  return kInt64;
}

}  // namespace

void write_parquet(const std::string& path, const std::vector<WriteColumn>& cols, int64_t rows, int64_t row_group_rows) {
  for (const auto& c : cols) {
    size_t n = c.kind == WriteColumn::kInt64 ? c.ints.size() : c.kind == WriteColumn::kString ? c.strs.size() : c.reals.size();
    size_t want = size_t(rows) * (c.kind == WriteColumn::kFloatList ? size_t(c.width) : 1);
    RYNN_CHECK(n == want) << "parquet column " << c.name << ": " << n << " values for " << rows << " rows";
    RYNN_CHECK(c.kind != WriteColumn::kFloatList || c.width > 0) << c.name;
  }
  if (row_group_rows <= 0) row_group_rows = std::max<int64_t>(rows, 1);

  FileMetaData meta;
  meta.created_by = "rynn";
  meta.num_rows = rows;
  SchemaElement root;
  root.name = "schema";
  root.num_children = int32_t(cols.size());
  meta.schema.push_back(root);
  for (const auto& c : cols) {
    if (c.kind == WriteColumn::kFloatList) {
      SchemaElement g, l, e;
      g.name = c.name;
      g.repetition = kOptional;
      g.num_children = 1;
      g.converted_type = 3;  // LIST
      g.logical_list = true;
      l.name = "list";
      l.repetition = kRepeated;
      l.num_children = 1;
      e.name = "element";
      e.type = kFloat;
      e.repetition = kRequired;
      meta.schema.insert(meta.schema.end(), {g, l, e});
    } else {
      SchemaElement e;
      e.name = c.name;
      e.type = physical(c.kind);
      if (c.kind == WriteColumn::kString) e.converted_type = 0;  // UTF8
      meta.schema.push_back(e);
    }
  }

  std::vector<uint8_t> file = {'P', 'A', 'R', '1'};
  for (int64_t r0 = 0; r0 < rows || (rows == 0 && r0 == 0); r0 += row_group_rows) {
    const int64_t r1 = std::min(rows, r0 + row_group_rows);
    RowGroup rg;
    rg.num_rows = r1 - r0;
    for (const auto& c : cols) {
      std::vector<uint8_t> page;  // levels + values, uncompressed
      int64_t num_values = r1 - r0;
      if (c.kind == WriteColumn::kFloatList) {
        num_values = (r1 - r0) * c.width;
        std::vector<uint32_t> rep(size_t(num_values), 1), def(size_t(num_values), 2);
        for (int64_t r = 0; r < r1 - r0; ++r) rep[size_t(r * c.width)] = 0;
        put_levels(&page, rep, 1);
        put_levels(&page, def, 2);
        for (int64_t i = r0 * c.width; i < r1 * c.width; ++i) put<float>(&page, float(c.reals[i]));
      } else {
        for (int64_t r = r0; r < r1; ++r) {
          if (c.kind == WriteColumn::kInt64) put<int64_t>(&page, c.ints[r]);
          else if (c.kind == WriteColumn::kFloat) put<float>(&page, float(c.reals[r]));
          else if (c.kind == WriteColumn::kDouble) put<double>(&page, c.reals[r]);
          else {
            put<uint32_t>(&page, uint32_t(c.strs[r].size()));
            page.insert(page.end(), c.strs[r].begin(), c.strs[r].end());
          }
        }
      }
      std::vector<uint8_t> compressed;
      compress_snappy(page.data(), page.size(), &compressed);
      PageHeader h;
      h.type = kDataPage;
      h.uncompressed_size = int32_t(page.size());
      h.compressed_size = int32_t(compressed.size());
      h.num_values = int32_t(num_values);
      h.encoding = kPlain;
      std::vector<uint8_t> header;
      encode_page_header(h, &header);
      ColumnMeta cm;
      cm.type = physical(c.kind);
      cm.path = c.kind == WriteColumn::kFloatList ? std::vector<std::string>{c.name, "list", "element"} : std::vector<std::string>{c.name};
      cm.codec = kSnappy;
      cm.num_values = num_values;
      cm.total_uncompressed_size = int64_t(header.size() + page.size());
      cm.total_compressed_size = int64_t(header.size() + compressed.size());
      cm.data_page_offset = int64_t(file.size());
      file.insert(file.end(), header.begin(), header.end());
      file.insert(file.end(), compressed.begin(), compressed.end());
      rg.total_byte_size += cm.total_uncompressed_size;
      rg.columns.push_back(cm);
    }
    meta.row_groups.push_back(std::move(rg));
    if (rows == 0) break;
  }
  std::vector<uint8_t> footer;
  encode_file_metadata(meta, &footer);
  file.insert(file.end(), footer.begin(), footer.end());
  put<uint32_t>(&file, uint32_t(footer.size()));
  file.insert(file.end(), {'P', 'A', 'R', '1'});

  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw_error(path, ": cannot create");
  f.write(reinterpret_cast<const char*>(file.data()), std::streamsize(file.size()));
  if (!f) throw_error(path, ": write failed");
}

}  // namespace rynn::data::parquet
