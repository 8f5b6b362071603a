// Which rank runs which run of a sweep under `mpirun -np R rynn sweep`, so that a data set or image tokenizer
// made on first use is made by one run only.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "train/sweep.h"

namespace rynn::train {

// Splits the runs over `world` ranks. With one rank: every run, in order. With more, a run that makes something
// on first use (its data set, its image tokenizer; `missing` names what is not on disk yet) goes into a wave:
// the runs of one wave make, between them, things no other run of the wave makes, so no two ranks make the same
// thing at once, and every rank waits for the others after each wave. A wave takes, in file order, each run
// with something still to make that shares none of it with the wave so far, then (to fill idle ranks) runs
// whose inputs are all made. The rest go round-robin, rank r taking rest[r], rest[r + world], ... Four suites'
// runs with their own data sets and a tokenizer already trained form one wave and all start at once; five runs
// on one missing data set are one run first, then the other four spread over the ranks.
struct SweepSchedule {
  std::vector<std::vector<std::vector<size_t>>> waves;  // waves[w][r]: rank r's runs in wave w
  std::vector<std::vector<size_t>> per_rank;           // after the waves
};
// What the run makes on first use and is not on disk yet: "data <data.path>" (no data set there) and
// "vq <tokenizer dir>" (no vq.json there); empty when both exist.
std::vector<std::string> first_use_missing(const RunConfig& cfg);
// `which`: the runs to schedule (indices into spec.runs, in order); empty: all of them.
SweepSchedule schedule_sweep(const SweepSpec& spec, int world,
                             const std::function<std::vector<std::string>(const RunConfig&)>& missing = first_use_missing,
                             const std::vector<size_t>& which = {});

}  // namespace rynn::train
