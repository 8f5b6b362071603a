#pragma once
// Deterministic random numbers: the same seed gives the same stream on every machine
// (no std::*_distribution, whose output differs between standard libraries).
#include <cstdint>

namespace rynn {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { this->seed(seed); }
  void seed(uint64_t s);
  uint64_t next_u64();                   // xoshiro256**
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  double normal();                       // N(0, 1), Box-Muller
  int64_t randint(int64_t n);            // [0, n)
  // State for checkpoints: 4 words.
  void get_state(uint64_t out[4]) const;
  void set_state(const uint64_t in[4]);

 private:
  uint64_t s_[4];
};

}  // namespace rynn
