// libFuzzer entry for the parquet reader: build standalone with
//   clang++ -fsanitize=fuzzer,address -I. tests/data/fuzz_parquet_entry.cpp <rynn_data + deps>
// Any input must either decode or throw rynn::Error; anything else (crash, InternalError, bad_alloc) is a bug.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/check.h"
#include "data/parquet/reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    auto f = rynn::data::parquet::ParquetFile::from_memory(std::vector<uint8_t>(data, data + size), "fuzz.parquet");
    for (int g = -1; g < f.num_row_groups(); ++g)
      for (const auto& leaf : f.leaves()) {
        auto c = f.read(leaf.name, g);
        if (c.is_list && (c.offsets.size() != size_t(c.rows) + 1 || c.offsets.back() != int64_t(c.num_values()))) __builtin_trap();
      }
  } catch (const rynn::Error&) {
  }
  return 0;
}
