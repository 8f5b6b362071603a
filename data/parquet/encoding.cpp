#include "data/parquet/encoding.h"

#include <snappy-c.h>
#include <zstd.h>

#include <cstring>

#include "core/check.h"
#include "data/parquet/metadata.h"

namespace rynn::data::parquet {

namespace {

struct Cursor {
  const uint8_t* p;
  const uint8_t* end;
  const std::string& where;
  const char* what;
  uint8_t byte() {
    if (p >= end) throw_error(where, ": ", what, ": truncated");
    return *p++;
  }
  uint64_t uvarint() {
    uint64_t v = 0;
    for (int s = 0; s < 64; s += 7) {
      uint8_t b = byte();
      v |= uint64_t(b & 0x7f) << s;
      if (!(b & 0x80)) return v;
    }
    throw_error(where, ": ", what, ": varint too long");
  }
  int64_t zigzag() {
    uint64_t u = uvarint();
    return int64_t(u >> 1) ^ -int64_t(u & 1);
  }
};

}  // namespace

int bit_width_of(uint32_t v) {
  int w = 0;
  while (v) {
    ++w;
    v >>= 1;
  }
  return w;
}

void decode_rle_hybrid(const uint8_t* data, size_t size, int bit_width, int64_t n, std::vector<uint32_t>* out,
                       const std::string& where) {
  if (bit_width < 0 || bit_width > 32) throw_error(where, ": RLE bit width ", bit_width, " out of range");
  out->clear();
  out->reserve(size_t(std::min<int64_t>(n, 1 << 20)));
  Cursor c{data, data + size, where, "RLE levels/indices"};
  const int byte_width = (bit_width + 7) / 8;
  while (int64_t(out->size()) < n) {
    uint64_t header = c.uvarint();
    if (header & 1) {  // bit-packed: (header >> 1) groups of 8 values
      uint64_t groups = header >> 1;
      if (groups == 0 || groups > (uint64_t(c.end - c.p) + 1)) throw_error(where, ": RLE bit-packed run past the end");
      uint64_t count = groups * 8;
      size_t bytes = size_t(groups) * bit_width;
      if (bytes > size_t(c.end - c.p)) {
        // The last run may be cut short by writers when it is padded; only as many values as needed are required.
        uint64_t need = uint64_t(n) - out->size();
        if (need * bit_width > uint64_t(c.end - c.p) * 8) throw_error(where, ": RLE bit-packed run truncated");
        bytes = size_t(c.end - c.p);
      }
      uint64_t bitpos = 0;
      for (uint64_t i = 0; i < count && int64_t(out->size()) < n; ++i) {
        uint64_t v = 0;
        for (int b = 0; b < bit_width; ++b, ++bitpos) {
          size_t byte = size_t(bitpos >> 3);
          if (byte >= bytes) throw_error(where, ": RLE bit-packed run truncated");
          v |= uint64_t((c.p[byte] >> (bitpos & 7)) & 1) << b;
        }
        out->push_back(uint32_t(v));
      }
      c.p += bytes;
    } else {  // RLE run: count, then the value in byte_width bytes
      uint64_t count = header >> 1;
      if (count == 0) throw_error(where, ": RLE run of length 0");
      if (size_t(c.end - c.p) < size_t(byte_width)) throw_error(where, ": RLE run value truncated");
      uint64_t v = 0;
      for (int b = 0; b < byte_width; ++b) v |= uint64_t(c.p[b]) << (8 * b);
      c.p += byte_width;
      if (bit_width < 32 && (v >> bit_width)) throw_error(where, ": RLE value wider than ", bit_width, " bits");
      uint64_t take = std::min<uint64_t>(count, uint64_t(n) - out->size());
      out->insert(out->end(), size_t(take), uint32_t(v));
    }
  }
}

void encode_rle_hybrid(const std::vector<uint32_t>& values, int bit_width, std::vector<uint8_t>* out) {
  const int byte_width = (bit_width + 7) / 8;
  size_t i = 0;
  while (i < values.size()) {
    size_t j = i;
    while (j < values.size() && values[j] == values[i]) ++j;
    uint64_t header = uint64_t(j - i) << 1;
    while (header >= 0x80) {
      out->push_back(uint8_t(header | 0x80));
      header >>= 7;
    }
    out->push_back(uint8_t(header));
    for (int b = 0; b < byte_width; ++b) out->push_back(uint8_t(values[i] >> (8 * b)));
    i = j;
  }
}

size_t decode_delta_binary_packed(const uint8_t* data, size_t size, int64_t n, std::vector<int64_t>* out,
                                  const std::string& where) {
  Cursor c{data, data + size, where, "DELTA_BINARY_PACKED"};
  uint64_t block = c.uvarint(), miniblocks = c.uvarint(), total = c.uvarint();
  int64_t value = c.zigzag();
  if (block == 0 || block % 128 || miniblocks == 0 || block % miniblocks || (block / miniblocks) % 32 || block > (1u << 20))
    throw_error(where, ": DELTA_BINARY_PACKED: bad block header");
  if (int64_t(total) < n) throw_error(where, ": DELTA_BINARY_PACKED: holds ", total, " values, page needs ", n);
  const uint64_t per_mini = block / miniblocks;
  out->clear();
  out->reserve(size_t(std::min<int64_t>(n, 1 << 20)));
  if (total > 0 && n > 0) out->push_back(value);
  std::vector<uint8_t> widths(static_cast<size_t>(miniblocks));
  while (int64_t(out->size()) < n) {
    int64_t min_delta = c.zigzag();
    for (auto& w : widths) {
      w = c.byte();
      if (w > 64) throw_error(where, ": DELTA_BINARY_PACKED: bit width ", int(w));
    }
    for (uint64_t m = 0; m < miniblocks && int64_t(out->size()) < n; ++m) {
      const int w = widths[m];
      size_t bytes = size_t(per_mini * w / 8);
      if (bytes > size_t(c.end - c.p)) throw_error(where, ": DELTA_BINARY_PACKED: miniblock truncated");
      uint64_t bitpos = 0;
      for (uint64_t i = 0; i < per_mini && int64_t(out->size()) < n; ++i) {
        uint64_t d = 0;
        for (int b = 0; b < w; ++b, ++bitpos) d |= uint64_t((c.p[bitpos >> 3] >> (bitpos & 7)) & 1) << b;
        value = int64_t(uint64_t(value) + uint64_t(min_delta) + d);  // wraps like the writer's arithmetic
        out->push_back(value);
      }
      c.p += bytes;
    }
  }
  return size_t(c.p - data);
}

void decompress(int codec, const uint8_t* src, size_t src_size, size_t uncompressed_size, std::vector<uint8_t>* out,
                const std::string& where) {
  // Sizes are checked against what the compressed stream itself declares before anything is allocated,
  // so a lying page header cannot make the reader reserve gigabytes.
  constexpr size_t kMaxPage = size_t(1) << 28;
  if (uncompressed_size > kMaxPage) throw_error(where, ": page uncompressed size ", uncompressed_size, " too large");
  if (codec == kUncompressed) {
    if (src_size != uncompressed_size) throw_error(where, ": uncompressed page sizes disagree");
    out->assign(src, src + src_size);
  } else if (codec == kSnappy) {
    size_t len = 0;
    if (snappy_uncompressed_length(reinterpret_cast<const char*>(src), src_size, &len) != SNAPPY_OK || len != uncompressed_size ||
        snappy_validate_compressed_buffer(reinterpret_cast<const char*>(src), src_size) != SNAPPY_OK)
      throw_error(where, ": corrupt snappy page");
    out->resize(uncompressed_size);
    if (snappy_uncompress(reinterpret_cast<const char*>(src), src_size, reinterpret_cast<char*>(out->data()), &len) != SNAPPY_OK)
      throw_error(where, ": corrupt snappy page");
  } else if (codec == kZstd) {
    const unsigned long long declared = ZSTD_getFrameContentSize(src, src_size);
    if (declared == ZSTD_CONTENTSIZE_ERROR) throw_error(where, ": corrupt zstd page");
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != uncompressed_size)
      throw_error(where, ": zstd page holds ", declared, " bytes, header says ", uncompressed_size);
    out->resize(uncompressed_size);
    size_t r = ZSTD_decompress(out->data(), uncompressed_size, src, src_size);
    if (ZSTD_isError(r) || r != uncompressed_size) throw_error(where, ": corrupt zstd page");
  } else {
    throw_error(where, ": compression codec ", codec, " not supported (UNCOMPRESSED, SNAPPY, ZSTD are)");
  }
}

void compress_snappy(const uint8_t* src, size_t size, std::vector<uint8_t>* out) {
  size_t len = snappy_max_compressed_length(size);
  out->resize(len);
  RYNN_CHECK(snappy_compress(reinterpret_cast<const char*>(src), size, reinterpret_cast<char*>(out->data()), &len) == SNAPPY_OK);
  out->resize(len);
}

}  // namespace rynn::data::parquet
