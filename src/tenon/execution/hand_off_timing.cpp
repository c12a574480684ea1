#include "tenon/execution/hand_off_timing.h"

namespace tenon::execution {

std::vector<HandOffTiming> hand_off_timings(const ExecutionDocument& execution) {
  std::vector<HandOffTiming> timings;
  for (const MotionRecord& carry : execution.motions) {
    if (carry.purpose != "hand_off_carry" || !carry.planned) continue;
    // The receiver's approach to the same hand-off comes right after the carry: the executor
    // plans the two as one step.
    for (const MotionRecord& approach : execution.motions) {
      if (approach.purpose != "hand_off_approach" || !approach.planned ||
          approach.operation != carry.operation || approach.input != carry.input ||
          approach.start_time < carry.end_time) {
        continue;
      }
      timings.push_back({.producer = carry.operation,
                         .assembly = carry.input,
                         .giver = carry.robot,
                         .receiver = approach.robot,
                         .start_time = carry.start_time,
                         .end_time = approach.end_time});
      break;
    }
  }
  return timings;
}

double mean_hand_off_seconds(const std::vector<HandOffTiming>& timings) {
  if (timings.empty()) return 0.0;
  double total = 0.0;
  for (const HandOffTiming& timing : timings) total += timing.seconds();
  return total / static_cast<double>(timings.size());
}

}  // namespace tenon::execution
