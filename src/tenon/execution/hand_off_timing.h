#pragma once

#include <string>
#include <vector>

#include "tenon/execution/execute.h"

namespace tenon::execution {

// What one realized regrasp took: the giver's carry to the hand-off pose and the receiver's
// approach to take the assembly there (grasp and release are instantaneous). With one robot
// moving at a time this is the time the regrasp adds to the makespan over keeping the grasp, up
// to the carries that follow either way: the figure to give `tenon plan --regrasp-cost`.
struct HandOffTiming {
  std::string producer;  // the operation whose output is regrasped
  std::string assembly;  // that output
  int giver = -1;
  int receiver = -1;
  double start_time = 0.0;  // s: the giver starts its carry to the hand-off pose
  double end_time = 0.0;    // s: the receiver holds the assembly
  [[nodiscard]] double seconds() const { return end_time - start_time; }
};

// Every hand-off whose two motions were planned, in execution order.
std::vector<HandOffTiming> hand_off_timings(const ExecutionDocument& execution);

// The mean of hand_off_timings' seconds, or 0 when there is none.
double mean_hand_off_seconds(const std::vector<HandOffTiming>& timings);

}  // namespace tenon::execution
