#pragma once
// Raw, 64-byte aligned memory for tensors, drawn from a pool of size classes so that a training step
// does not call malloc for every activation: freed blocks are kept and reused by the next step.
#include <cstddef>
#include <cstdint>
#include <memory>

namespace rynn {

class Storage {
 public:
  explicit Storage(size_t bytes);  // contents undefined
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;
  void* data() { return data_; }
  const void* data() const { return data_; }
  size_t bytes() const { return bytes_; }

 private:
  void* data_ = nullptr;
  size_t bytes_ = 0;
  size_t capacity_ = 0;
};

struct PoolStats {
  uint64_t allocations = 0;  // Storage objects created
  uint64_t pool_hits = 0;    // ... served from the pool without malloc
  uint64_t bytes_cached = 0;  // bytes held in the free lists now
};
PoolStats pool_stats();
void pool_release_all();  // return every cached block to the system

}  // namespace rynn
