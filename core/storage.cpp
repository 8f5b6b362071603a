#include "core/storage.h"

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <vector>

namespace rynn {

namespace {
// Size classes: powers of two from 64 bytes up; blocks above 1 GiB are not cached.
constexpr int kClasses = 31;
constexpr size_t kMaxCached = size_t(1) << 30;

struct Pool {
  std::mutex mu;
  std::vector<void*> free[kClasses];
  PoolStats stats;
  ~Pool() {
    for (auto& l : free)
      for (void* p : l) std::free(p);
  }
};
Pool& pool() {
  static Pool* p = new Pool();  // never destroyed: tensors may outlive static destruction order
  return *p;
}
// RYNN_POISON_MEMORY=1 fills every new storage with 0xFF bytes (a float NaN), the way MALLOC_PERTURB_ does for
// malloc: a kernel that reads an element it never wrote then shows up as NaN instead of as a silent, history-
// dependent value. Read once; meant for tests and debugging.
bool poison_memory() {
  static const bool on = [] {
    const char* v = std::getenv("RYNN_POISON_MEMORY");
    return v && *v && *v != '0';
  }();
  return on;
}
int size_class(size_t bytes, size_t* cap) {
  size_t c = 64;
  int k = 0;
  while (c < bytes) {
    c <<= 1;
    ++k;
  }
  *cap = c;
  return k;
}
}  // namespace

Storage::Storage(size_t bytes) : bytes_(bytes) {
  if (bytes == 0) bytes = 1;
  struct Poison {  // runs when the constructor returns, whichever branch found the block
    Storage* s;
    ~Poison() {
      if (poison_memory() && s->data_) std::memset(s->data_, 0xFF, s->bytes_);
    }
  } poison{this};
  int k = size_class(bytes, &capacity_);
  Pool& p = pool();
  if (capacity_ <= kMaxCached) {
    std::lock_guard<std::mutex> g(p.mu);
    p.stats.allocations++;
    if (!p.free[k].empty()) {
      data_ = p.free[k].back();
      p.free[k].pop_back();
      p.stats.pool_hits++;
      p.stats.bytes_cached -= capacity_;
      return;
    }
  } else {
    std::lock_guard<std::mutex> g(p.mu);
    p.stats.allocations++;
  }
  data_ = std::aligned_alloc(64, capacity_);
  if (!data_) throw std::bad_alloc();
}

Storage::~Storage() {
  if (!data_) return;
  if (capacity_ <= kMaxCached) {
    size_t cap;
    int k = size_class(capacity_, &cap);
    Pool& p = pool();
    std::lock_guard<std::mutex> g(p.mu);
    p.free[k].push_back(data_);
    p.stats.bytes_cached += capacity_;
  } else {
    std::free(data_);
  }
}

PoolStats pool_stats() {
  std::lock_guard<std::mutex> g(pool().mu);
  return pool().stats;
}

void pool_release_all() {
  Pool& p = pool();
  std::lock_guard<std::mutex> g(p.mu);
  for (auto& l : p.free) {
    for (void* ptr : l) std::free(ptr);
    l.clear();
  }
  p.stats.bytes_cached = 0;
}

}  // namespace rynn
