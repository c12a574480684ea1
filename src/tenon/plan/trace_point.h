#pragma once

namespace tenon::plan {

// One improvement of a run's best plan, as seconds since the planner started. Planners report
// them while they run; a plan file records them as its trace.
struct TracePoint {
  double seconds = 0.0;
  int regrasps = 0;
  int transfers_imposed = 0;
};

}  // namespace tenon::plan
