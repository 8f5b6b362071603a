#pragma once
// Parquet value and level encodings: RLE/bit-packed hybrid, DELTA_BINARY_PACKED, and page decompression.
// Each decoder reads a bounded span and throws rynn::Error with `where` (file: column) on malformed input.
#include <cstdint>
#include <string>
#include <vector>

namespace rynn::data::parquet {

// RLE / bit-packed hybrid of `bit_width` bits per value (0..32); decodes exactly n values into out.
void decode_rle_hybrid(const uint8_t* data, size_t size, int bit_width, int64_t n, std::vector<uint32_t>* out,
                       const std::string& where);
// Encodes values as RLE runs (what rynn's writer emits for levels).
void encode_rle_hybrid(const std::vector<uint32_t>& values, int bit_width, std::vector<uint8_t>* out);

// DELTA_BINARY_PACKED integers (INT32/INT64); returns the bytes consumed.
size_t decode_delta_binary_packed(const uint8_t* data, size_t size, int64_t n, std::vector<int64_t>* out,
                                  const std::string& where);

// Decompresses a page body; `codec` is parquet's CompressionCodec.
void decompress(int codec, const uint8_t* src, size_t src_size, size_t uncompressed_size, std::vector<uint8_t>* out,
                const std::string& where);
void compress_snappy(const uint8_t* src, size_t size, std::vector<uint8_t>* out);

int bit_width_of(uint32_t max_value);

}  // namespace rynn::data::parquet
