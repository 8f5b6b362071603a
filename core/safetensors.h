#pragma once
// safetensors files: 8-byte little-endian header length, a JSON header ({name: {dtype, shape, data_offsets}},
// optional "__metadata__"), then raw little-endian data. F32, F16 and BF16 load as F32 (I64/U8 as they are).
// Every malformed input is a rynn::Error naming the file and the tensor or field; nothing is trusted.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/tensor.h"

namespace rynn {

struct SafetensorsEntry {
  std::string name;
  std::string dtype;  // "F32", "F16", "BF16", "F64", "I64", "I32", "U8"
  Shape shape;
  uint64_t begin = 0, end = 0;  // byte offsets into the data section
};

struct SafetensorsHeader {
  std::vector<SafetensorsEntry> entries;
  std::map<std::string, std::string> metadata;
  uint64_t data_start = 0;  // 8 + header length
};

// Parses and validates the header of a whole file held in memory (`bytes` of `size`); `file` is for messages.
SafetensorsHeader parse_safetensors_header(const uint8_t* bytes, size_t size, const std::string& file);

// Loads every tensor. A path ending in ".index.json" loads all shards named by its "weight_map".
std::map<std::string, Tensor> load_safetensors(const std::string& path,
                                               std::map<std::string, std::string>* metadata = nullptr);

// Writes atomically: a temporary file in the same directory, fsync, rename over `path`.
void save_safetensors(const std::string& path, const std::map<std::string, Tensor>& tensors,
                      const std::map<std::string, std::string>& metadata = {});

// Write `bytes` to `path` atomically (temporary file, fsync, rename). Used by every writer of results.
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace rynn
