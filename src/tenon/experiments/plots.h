#pragma once

#include <string>
#include <vector>

#include "tenon/experiments/bench.h"

namespace tenon::experiments {

// Fig. 5 of the paper from the anytime runs of one instance: for each number of regrasps, the
// mean time at which the runs reached it, with the standard deviation as a horizontal bar; runs
// are split into series by the number of regrasps they ended with.
struct RegraspLevel {
  int regrasps = 0;
  int runs = 0;  // runs of the series that reached this level
  double mean_seconds = 0.0;
  double stddev_seconds = 0.0;
};
struct RegraspSeries {
  int final_regrasps = 0;
  int runs = 0;
  std::vector<RegraspLevel> levels;  // from the all-regrasps plan down to final_regrasps
};
std::vector<RegraspSeries> regrasp_series(const std::vector<RunRecord>& runs,
                                          const std::string& instance);

// Writes <stem>.dat, <stem>.gp and, by running gnuplot on the script, <stem>.png under `folder`.
// Returns false (and says why in `error`) when gnuplot is missing or fails; the data and script
// are written either way.
bool plot_regrasps(const std::vector<RunRecord>& runs, const std::string& instance,
                   const std::string& folder, const std::string& stem, std::string& error);
// Transfers solved against time, one step line per anytime run of the instance.
bool plot_transfers(const std::vector<RunRecord>& runs, const std::string& instance,
                    const std::string& folder, const std::string& stem, std::string& error);

}  // namespace tenon::experiments
