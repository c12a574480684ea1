#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

namespace tenon {

// Why a long computation stopped. kNone means "keep going".
enum class StopReason {
  kNone,
  kCompleted,    // the computation ran to its natural end (not produced by a StopCondition)
  kTimeLimit,    // a deadline passed
  kInterrupt,    // an external request (Ctrl-C, another thread)
  kRegraspCost,  // the paper's rule: time without improvement exceeds the cost of the regrasps left
  kTarget,       // the target quality was reached
  kBudget,       // a node or step budget ran out
};

std::string_view to_string(StopReason reason);

// A condition polled by every long call. Conditions are shared, immutable from the caller's view
// and thread-safe to poll: a search polls while another thread may request a stop.
class StopCondition {
 public:
  virtual ~StopCondition() = default;
  // The reason to stop now, or kNone.
  [[nodiscard]] virtual StopReason check() const = 0;
  [[nodiscard]] bool should_stop() const { return check() != StopReason::kNone; }
};
using StopConditionPtr = std::shared_ptr<const StopCondition>;

// A flag another thread (or a signal handler) raises; async-signal-safe to raise.
class StopFlag {
 public:
  void request() noexcept { requested_.store(true, std::memory_order_relaxed); }
  void reset() noexcept { requested_.store(false, std::memory_order_relaxed); }
  [[nodiscard]] bool requested() const noexcept {
    return requested_.load(std::memory_order_relaxed);
  }

 private:
  std::atomic<bool> requested_{false};
};

using SteadyClock = std::chrono::steady_clock;

StopConditionPtr stop_never();
// Stops once `seconds` have passed from the moment of the call. A limit beyond the steady clock's
// range (about 292 years), or infinity, never stops; NaN or a negative limit stops at once.
StopConditionPtr stop_after(double seconds);
StopConditionPtr stop_at(SteadyClock::time_point deadline);
StopConditionPtr stop_on_flag(std::shared_ptr<const StopFlag> flag,
                              StopReason reason = StopReason::kInterrupt);
StopConditionPtr stop_when(std::function<StopReason()> predicate);
// Stops as soon as any member does; reports the first member's reason, in order.
StopConditionPtr stop_any(std::vector<StopConditionPtr> members);

// Seconds since construction, on the steady clock.
class Stopwatch {
 public:
  Stopwatch() : start_(SteadyClock::now()) {}
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(SteadyClock::now() - start_).count();
  }
  void restart() { start_ = SteadyClock::now(); }

 private:
  SteadyClock::time_point start_;
};

}  // namespace tenon
