#pragma once
// Seconds of CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID): the benchmarks here time by it, so their
// figures hold on a machine other jobs are using.
#include <time.h>

inline double thread_cpu_s() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
