#include "data/parquet/reader.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>

#include "core/check.h"
#include "data/parquet/encoding.h"

namespace rynn::data::parquet {

namespace {

constexpr int64_t kMaxPageValues = int64_t(1) << 26;
constexpr int64_t kMaxFooter = int64_t(1) << 26;

std::vector<uint8_t> read_bytes(const std::string& path, int64_t offset, int64_t size) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw_error(path, ": cannot open");
  std::vector<uint8_t> buf(static_cast<size_t>(size));
  f.seekg(offset);
  f.read(reinterpret_cast<char*>(buf.data()), size);
  if (f.gcount() != size) throw_error(path, ": short read at byte ", offset);
  return buf;
}

uint32_t le32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// Values of one page, appended to the chunk's typed storage.
struct ValueSink {
  int32_t type;
  int32_t type_length;
  std::vector<int64_t>* ints;
  std::vector<double>* reals;
  std::vector<std::string>* strs;
};

void decode_plain(const uint8_t* p, size_t size, int64_t n, const ValueSink& s, const std::string& where) {
  auto need = [&](size_t bytes) {
    if (bytes > size) throw_error(where, ": PLAIN values truncated (", n, " values need ", bytes, " bytes, page has ", size, ")");
  };
  switch (s.type) {
    case kBoolean:
      need(size_t((n + 7) / 8));
      for (int64_t i = 0; i < n; ++i) s.ints->push_back((p[i >> 3] >> (i & 7)) & 1);
      return;
    case kInt32:
      need(size_t(n) * 4);
      for (int64_t i = 0; i < n; ++i) s.ints->push_back(int32_t(le32(p + 4 * i)));
      return;
    case kInt64:
      need(size_t(n) * 8);
      for (int64_t i = 0; i < n; ++i) {
        int64_t v;
        std::memcpy(&v, p + 8 * i, 8);
        s.ints->push_back(v);
      }
      return;
    case kFloat:
      need(size_t(n) * 4);
      for (int64_t i = 0; i < n; ++i) {
        float v;
        std::memcpy(&v, p + 4 * i, 4);
        s.reals->push_back(v);
      }
      return;
    case kDouble:
      need(size_t(n) * 8);
      for (int64_t i = 0; i < n; ++i) {
        double v;
        std::memcpy(&v, p + 8 * i, 8);
        s.reals->push_back(v);
      }
      return;
    case kByteArray: {
      size_t pos = 0;
      for (int64_t i = 0; i < n; ++i) {
        if (size - pos < 4) throw_error(where, ": BYTE_ARRAY length truncated");
        uint32_t len = le32(p + pos);
        pos += 4;
        if (len > size - pos) throw_error(where, ": BYTE_ARRAY value past the end of the page");
        s.strs->emplace_back(reinterpret_cast<const char*>(p + pos), len);
        pos += len;
      }
      return;
    }
    case kFixedLenByteArray: {
      if (s.type_length <= 0) throw_error(where, ": FIXED_LEN_BYTE_ARRAY without a length");
      need(size_t(n) * size_t(s.type_length));
      for (int64_t i = 0; i < n; ++i) s.strs->emplace_back(reinterpret_cast<const char*>(p + i * s.type_length), s.type_length);
      return;
    }
    default: throw_error(where, ": physical type ", type_name(s.type), " not supported");
  }
}

void decode_byte_stream_split(const uint8_t* p, size_t size, int64_t n, const ValueSink& s, const std::string& where) {
  const int w = s.type == kFloat ? 4 : s.type == kDouble ? 8 : 0;
  if (!w) throw_error(where, ": BYTE_STREAM_SPLIT for ", type_name(s.type), " not supported");
  if (size_t(n) * w > size) throw_error(where, ": BYTE_STREAM_SPLIT values truncated");
  for (int64_t i = 0; i < n; ++i) {
    uint8_t b[8];
    for (int k = 0; k < w; ++k) b[k] = p[size_t(k) * size_t(n) + size_t(i)];
    if (w == 4) {
      float v;
      std::memcpy(&v, b, 4);
      s.reals->push_back(v);
    } else {
      double v;
      std::memcpy(&v, b, 8);
      s.reals->push_back(v);
    }
  }
}

// Dictionary storage for one column chunk.
struct Dict {
  bool present = false;
  std::vector<int64_t> ints;
  std::vector<double> reals;
  std::vector<std::string> strs;
  size_t size(int32_t type) const {
    return (type == kFloat || type == kDouble) ? reals.size() : (type == kByteArray || type == kFixedLenByteArray) ? strs.size() : ints.size();
  }
};

void decode_values(int encoding, const uint8_t* p, size_t size, int64_t n, const ValueSink& s, const Dict& dict,
                   const std::string& where) {
  if (encoding == kPlain) return decode_plain(p, size, n, s, where);
  if (encoding == kPlainDictionary || encoding == kRleDictionary) {
    if (!dict.present) throw_error(where, ": dictionary-encoded page without a dictionary page");
    if (n == 0) return;
    if (size < 1) throw_error(where, ": dictionary indices truncated");
    std::vector<uint32_t> idx;
    decode_rle_hybrid(p + 1, size - 1, p[0], n, &idx, where);
    const size_t dn = dict.size(s.type);
    for (uint32_t i : idx) {
      if (i >= dn) throw_error(where, ": dictionary index ", i, " >= dictionary size ", dn);
      if (s.type == kFloat || s.type == kDouble) s.reals->push_back(dict.reals[i]);
      else if (s.type == kByteArray || s.type == kFixedLenByteArray) s.strs->push_back(dict.strs[i]);
      else s.ints->push_back(dict.ints[i]);
    }
    return;
  }
  if (encoding == kDeltaBinaryPacked) {
    if (s.type != kInt32 && s.type != kInt64) throw_error(where, ": DELTA_BINARY_PACKED for ", type_name(s.type));
    std::vector<int64_t> v;
    decode_delta_binary_packed(p, size, n, &v, where);
    for (int64_t x : v) s.ints->push_back(s.type == kInt32 ? int64_t(int32_t(x)) : x);
    return;
  }
  if (encoding == kDeltaLengthByteArray) {
    if (s.type != kByteArray) throw_error(where, ": DELTA_LENGTH_BYTE_ARRAY for ", type_name(s.type));
    std::vector<int64_t> lens;
    size_t pos = decode_delta_binary_packed(p, size, n, &lens, where);
    for (int64_t len : lens) {
      if (len < 0 || size_t(len) > size - pos) throw_error(where, ": DELTA_LENGTH_BYTE_ARRAY value past the end");
      s.strs->emplace_back(reinterpret_cast<const char*>(p + pos), size_t(len));
      pos += size_t(len);
    }
    return;
  }
  if (encoding == kByteStreamSplit) return decode_byte_stream_split(p, size, n, s, where);
  throw_error(where, ": value encoding ", encoding, " not supported");
}

}  // namespace

ParquetFile::ParquetFile(const std::string& path) : path_(path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw_error(path, ": cannot open parquet file");
  file_size_ = int64_t(f.tellg());
  init();
}

ParquetFile ParquetFile::from_memory(std::vector<uint8_t> bytes, const std::string& name) {
  ParquetFile p;
  p.path_ = name;
  p.memory_ = std::move(bytes);
  p.in_memory_ = true;
  p.file_size_ = int64_t(p.memory_.size());
  p.init();
  return p;
}

std::vector<uint8_t> ParquetFile::bytes(int64_t offset, int64_t size) const {
  if (!in_memory_) return read_bytes(path_, offset, size);
  if (offset < 0 || size < 0 || offset > file_size_ || size > file_size_ - offset) throw_error(path_, ": read past the end");
  return std::vector<uint8_t>(memory_.begin() + offset, memory_.begin() + offset + size);
}

void ParquetFile::init() {
  const std::string& path = path_;
  if (file_size_ < 12) throw_error(path, ": not a parquet file (", file_size_, " bytes)");
  auto head = bytes(0, 4);
  auto tail = bytes(file_size_ - 8, 8);
  if (std::memcmp(head.data(), "PAR1", 4) || std::memcmp(tail.data() + 4, "PAR1", 4))
    throw_error(path, ": not a parquet file (missing PAR1 magic; truncated?)");
  int64_t footer_len = le32(tail.data());
  if (footer_len <= 0 || footer_len > kMaxFooter || footer_len > file_size_ - 12)
    throw_error(path, ": footer length ", footer_len, " does not fit the file");
  auto footer = bytes(file_size_ - 8 - footer_len, footer_len);
  meta_ = decode_file_metadata(footer.data(), footer.size(), path);

  // Walk the schema tree (depth-first, root first) to find the leaves and their levels.
  const auto& sc = meta_.schema;
  if (sc.empty() || sc[0].num_children <= 0) throw_error(path, ": schema: empty");
  size_t next = 1;
  std::vector<std::string> stack;
  std::function<void(int, int, int, int)> walk = [&](int depth, int def, int rep, int list_def) {
    if (next >= sc.size()) throw_error(path, ": schema: fewer elements than num_children says");
    if (depth > 16) throw_error(path, ": schema: nested too deep");
    const SchemaElement& e = sc[next++];
    int d = def + (e.repetition != kRequired ? 1 : 0);
    int r = rep + (e.repetition == kRepeated ? 1 : 0);
    int ld = e.repetition == kRepeated ? d : list_def;
    stack.push_back(e.name);
    if (e.num_children > 0 || e.type < 0) {
      if (e.num_children <= 0 || e.num_children > int(sc.size())) throw_error(path, ": schema: group ", e.name, " has bad num_children");
      for (int i = 0; i < e.num_children; ++i) walk(depth + 1, d, r, ld);
    } else {
      LeafInfo l;
      l.path = stack;
      l.name = stack[0];
      l.type = e.type;
      l.type_length = e.type_length;
      l.max_def = d;
      l.max_rep = r;
      l.list_def = ld;
      leaves_.push_back(std::move(l));
    }
    stack.pop_back();
  };
  for (int i = 0; i < sc[0].num_children; ++i) walk(1, 0, 0, 0);
  if (next != sc.size()) throw_error(path, ": schema: ", sc.size() - next, " elements not reached from the root");
  int64_t rows = 0;
  for (size_t g = 0; g < meta_.row_groups.size(); ++g) {
    const auto& rg = meta_.row_groups[g];
    if (rg.columns.size() != leaves_.size())
      throw_error(path, ": row group ", g, ": ", rg.columns.size(), " column chunks, schema has ", leaves_.size(), " leaves");
    if (rg.num_rows < 0) throw_error(path, ": row group ", g, ": negative num_rows");
    for (size_t c = 0; c < leaves_.size(); ++c)
      if (rg.columns[c].path != leaves_[c].path) throw_error(path, ": row group ", g, ": column ", c, " path does not match the schema");
    rows += rg.num_rows;
  }
  if (rows != meta_.num_rows) throw_error(path, ": num_rows ", meta_.num_rows, " but row groups hold ", rows);
}

int ParquetFile::find(const std::string& name) const {
  for (size_t i = 0; i < leaves_.size(); ++i)
    if (leaves_[i].name == name) return int(i);
  return -1;
}

void ParquetFile::read_chunk(int leaf_index, int g, Column* out) const {
  const LeafInfo& leaf = leaves_[leaf_index];
  const ColumnMeta& cm = meta_.row_groups[g].columns[leaf_index];
  const std::string where = path_ + ": column " + leaf.name + " (row group " + std::to_string(g) + ")";
  if (leaf.max_rep > 1) throw_error(where, ": nested lists (repetition level ", leaf.max_rep, ") not supported");
  if (cm.type != leaf.type) throw_error(where, ": chunk type ", type_name(cm.type), " differs from schema ", type_name(leaf.type));
  int64_t start = cm.data_page_offset;
  if (cm.dictionary_page_offset > 0 && cm.dictionary_page_offset < start) start = cm.dictionary_page_offset;
  const int64_t size = cm.total_compressed_size;
  if (start < 4 || size <= 0 || start > file_size_ - 8 || size > file_size_ - 8 - start)
    throw_error(where, ": column chunk [", start, ", +", size, ") outside the file");
  if (cm.num_values < 0 || cm.num_values > kMaxPageValues * 16) throw_error(where, ": bad num_values ", cm.num_values);
  auto chunk = bytes(start, size);

  Dict dict;
  ValueSink sink{leaf.type, leaf.type_length, &out->ints, &out->reals, &out->strs};
  std::vector<uint32_t> rep, def;
  std::vector<uint8_t> buf;
  const int64_t rows_expected = meta_.row_groups[g].num_rows;
  int64_t rows_here = 0, values_seen = 0;
  size_t pos = 0;
  while (values_seen < cm.num_values) {
    if (pos >= chunk.size()) throw_error(where, ": pages hold ", values_seen, " values, metadata says ", cm.num_values);
    size_t hsize = 0;
    PageHeader h = decode_page_header(chunk.data() + pos, chunk.size() - pos, where, &hsize);
    pos += hsize;
    if (size_t(h.compressed_size) > chunk.size() - pos) throw_error(where, ": page of ", h.compressed_size, " bytes past the chunk end");
    const uint8_t* body = chunk.data() + pos;
    pos += size_t(h.compressed_size);
    if (h.num_values > kMaxPageValues) throw_error(where, ": page num_values ", h.num_values, " too large");

    if (h.type == kDictionaryPage) {
      if (dict.present) throw_error(where, ": second dictionary page");
      decompress(cm.codec, body, size_t(h.compressed_size), size_t(h.uncompressed_size), &buf, where);
      ValueSink ds{leaf.type, leaf.type_length, &dict.ints, &dict.reals, &dict.strs};
      if (h.encoding != kPlain && h.encoding != kPlainDictionary) throw_error(where, ": dictionary page encoding ", h.encoding);
      decode_plain(buf.data(), buf.size(), h.num_values, ds, where + " dictionary");
      dict.present = true;
      continue;
    }
    if (h.type != kDataPage && h.type != kDataPageV2) continue;  // index pages are skipped
    const int64_t n = h.num_values;
    const uint8_t* vals;
    size_t vals_size;
    rep.clear();
    def.clear();
    if (h.type == kDataPage) {
      decompress(cm.codec, body, size_t(h.compressed_size), size_t(h.uncompressed_size), &buf, where);
      size_t p = 0;
      auto levels = [&](int max_level, std::vector<uint32_t>* out_levels, const char* what) {
        if (buf.size() - p < 4) throw_error(where, ": ", what, " levels length truncated");
        uint32_t len = le32(buf.data() + p);
        p += 4;
        if (len > buf.size() - p) throw_error(where, ": ", what, " levels past the page end");
        decode_rle_hybrid(buf.data() + p, len, bit_width_of(uint32_t(max_level)), n, out_levels, where + " " + what + " levels");
        p += len;
      };
      if (leaf.max_rep > 0) levels(leaf.max_rep, &rep, "repetition");
      if (leaf.max_def > 0) levels(leaf.max_def, &def, "definition");
      vals = buf.data() + p;
      vals_size = buf.size() - p;
    } else {
      if (h.rep_levels_length < 0 || h.def_levels_length < 0 ||
          int64_t(h.rep_levels_length) + h.def_levels_length > h.compressed_size ||
          int64_t(h.rep_levels_length) + h.def_levels_length > h.uncompressed_size)
        throw_error(where, ": v2 page level lengths exceed the page");
      const size_t rl = size_t(h.rep_levels_length), dl = size_t(h.def_levels_length);
      if (leaf.max_rep > 0) decode_rle_hybrid(body, rl, bit_width_of(uint32_t(leaf.max_rep)), n, &rep, where + " repetition levels");
      if (leaf.max_def > 0) decode_rle_hybrid(body + rl, dl, bit_width_of(uint32_t(leaf.max_def)), n, &def, where + " definition levels");
      const size_t csize = size_t(h.compressed_size) - rl - dl, usize = size_t(h.uncompressed_size) - rl - dl;
      if (h.is_compressed) {
        decompress(cm.codec, body + rl + dl, csize, usize, &buf, where);
      } else {
        buf.assign(body + rl + dl, body + rl + dl + csize);
      }
      vals = buf.data();
      vals_size = buf.size();
    }
    int64_t present = n;
    if (leaf.max_def > 0) {
      present = 0;
      for (uint32_t d : def) {
        if (int(d) > leaf.max_def) throw_error(where, ": definition level ", d, " > max ", leaf.max_def);
        present += (int(d) == leaf.max_def);
      }
    }
    for (uint32_t r : rep)
      if (int(r) > leaf.max_rep) throw_error(where, ": repetition level ", r, " > max ", leaf.max_rep);
    const size_t before = out->num_values();
    decode_values(h.encoding, vals, vals_size, present, sink, dict, where);
    if (out->num_values() - before != size_t(present)) throw_error(where, ": decoded ", out->num_values() - before, " values, expected ", present);

    // Assemble rows from levels. Null flat values and null list elements become NaN / 0 / "".
    std::vector<int64_t>* iv = &out->ints;
    std::vector<double>* rv = &out->reals;
    std::vector<std::string>* sv = &out->strs;
    auto insert_null = [&](size_t at) {
      if (out->is_int()) iv->insert(iv->begin() + at, 0);
      else if (out->is_real()) rv->insert(rv->begin() + at, NAN);
      else sv->insert(sv->begin() + at, std::string());
    };
    if (leaf.max_rep == 0) {
      if (leaf.max_def > 0 && present != n) {
        // Spread values to their rows: rebuild this page's tail with nulls in place.
        size_t at = before;
        for (int64_t i = 0; i < n; ++i, ++at) {
          if (int(def[i]) != leaf.max_def) insert_null(at);
        }
      }
      for (int64_t i = 0; i < n; ++i) out->null_row.push_back(leaf.max_def > 0 && int(def[i]) != leaf.max_def);
      rows_here += n;
    } else {
      size_t at = before;
      for (int64_t i = 0; i < n; ++i) {
        if (rep[i] == 0) {
          out->offsets.push_back(int64_t(at));
          ++rows_here;
        } else if (rows_here == 0) {
          throw_error(where, ": first repetition level is not 0");
        }
        const int d = int(def.empty() ? leaf.max_def : def[i]);
        if (d >= leaf.list_def) {
          if (d != leaf.max_def) insert_null(at);
          ++at;
        }
      }
    }
    values_seen += n;
  }
  if (rows_here != rows_expected) throw_error(where, ": pages hold ", rows_here, " rows, row group says ", rows_expected);
  out->rows += rows_here;
}

Column ParquetFile::read(const std::string& name, int row_group) const {
  int leaf = find(name);
  if (leaf < 0) throw_error(path_, ": no column '", name, "'");
  Column c;
  c.name = name;
  c.type = leaves_[leaf].type;
  c.is_list = leaves_[leaf].max_rep > 0;
  if (row_group >= num_row_groups()) throw_error(path_, ": row group ", row_group, " of ", num_row_groups());
  for (int g = 0; g < num_row_groups(); ++g)
    if (row_group < 0 || g == row_group) read_chunk(leaf, g, &c);
  if (c.is_list) c.offsets.push_back(int64_t(c.num_values()));
  return c;
}

std::vector<int64_t> ParquetFile::read_ints(const std::string& name, int row_group) const {
  Column c = read(name, row_group);
  if (!c.is_int() || c.is_list) throw_error(path_, ": column ", name, ": expected an integer column, found ", type_name(c.type), c.is_list ? " list" : "");
  for (int64_t r = 0; r < c.rows; ++r)
    if (c.null_row[r]) throw_error(path_, ": column ", name, ": null in row ", r);
  return c.ints;
}

std::vector<double> ParquetFile::read_reals(const std::string& name, int row_group) const {
  Column c = read(name, row_group);
  if (c.is_list || !(c.is_int() || c.is_real())) throw_error(path_, ": column ", name, ": expected a number column, found ", type_name(c.type), c.is_list ? " list" : "");
  std::vector<double> v(static_cast<size_t>(c.rows));
  for (int64_t r = 0; r < c.rows; ++r) v[r] = c.number(r);
  return v;
}

std::vector<std::string> ParquetFile::read_strings(const std::string& name, int row_group) const {
  Column c = read(name, row_group);
  if (c.type != kByteArray && c.type != kFixedLenByteArray) throw_error(path_, ": column ", name, ": expected strings, found ", type_name(c.type));
  return c.strs;
}

std::vector<float> ParquetFile::read_float_rows(const std::string& name, int* width, int row_group) const {
  Column c = read(name, row_group);
  if (!c.is_list || !c.is_real()) throw_error(path_, ": column ", name, ": expected LIST<float>, found ", type_name(c.type), c.is_list ? " list" : "");
  int w = *width;
  for (int64_t r = 0; r < c.rows; ++r) {
    int64_t len = c.offsets[r + 1] - c.offsets[r];
    if (w == 0 && r == 0) w = int(len);
    if (len != w) throw_error(path_, ": column ", name, ": row ", r, " has ", len, " values, expected ", w);
  }
  *width = w;
  std::vector<float> out(c.reals.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = float(c.reals[i]);
  return out;
}

}  // namespace rynn::data::parquet
