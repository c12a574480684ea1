#include "tenon/core/stop.h"

#include <utility>

namespace tenon {

std::string_view to_string(StopReason reason) {
  switch (reason) {
    case StopReason::kNone:
      return "none";
    case StopReason::kCompleted:
      return "completed";
    case StopReason::kTimeLimit:
      return "time_limit";
    case StopReason::kInterrupt:
      return "interrupt";
    case StopReason::kRegraspCost:
      return "regrasp_cost";
    case StopReason::kTarget:
      return "target";
    case StopReason::kBudget:
      return "budget";
  }
  return "unknown";
}

namespace {

class NeverStop final : public StopCondition {
 public:
  StopReason check() const override { return StopReason::kNone; }
};

class DeadlineStop final : public StopCondition {
 public:
  explicit DeadlineStop(SteadyClock::time_point deadline) : deadline_(deadline) {}
  StopReason check() const override {
    return SteadyClock::now() >= deadline_ ? StopReason::kTimeLimit : StopReason::kNone;
  }

 private:
  SteadyClock::time_point deadline_;
};

class FlagStop final : public StopCondition {
 public:
  FlagStop(std::shared_ptr<const StopFlag> flag, StopReason reason)
      : flag_(std::move(flag)), reason_(reason) {}
  StopReason check() const override { return flag_->requested() ? reason_ : StopReason::kNone; }

 private:
  std::shared_ptr<const StopFlag> flag_;
  StopReason reason_;
};

class PredicateStop final : public StopCondition {
 public:
  explicit PredicateStop(std::function<StopReason()> predicate)
      : predicate_(std::move(predicate)) {}
  StopReason check() const override { return predicate_(); }

 private:
  std::function<StopReason()> predicate_;
};

class AnyStop final : public StopCondition {
 public:
  explicit AnyStop(std::vector<StopConditionPtr> members) : members_(std::move(members)) {}
  StopReason check() const override {
    for (const auto& member : members_) {
      if (!member) continue;
      const StopReason reason = member->check();
      if (reason != StopReason::kNone) return reason;
    }
    return StopReason::kNone;
  }

 private:
  std::vector<StopConditionPtr> members_;
};

}  // namespace

StopConditionPtr stop_never() {
  return std::make_shared<NeverStop>();
}

StopConditionPtr stop_after(double seconds) {
  const SteadyClock::time_point now = SteadyClock::now();
  // The clock counts nanoseconds in 64 bits (about 292 years): a limit past its end cannot be
  // reached, and converting it would wrap to a deadline in the past, so it means no limit.
  const double seconds_left_on_clock =
      std::chrono::duration<double>(SteadyClock::time_point::max() - now).count();
  if (seconds >= seconds_left_on_clock) return stop_never();
  const auto duration = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(seconds > 0.0 ? seconds : 0.0));
  return std::make_shared<DeadlineStop>(now + duration);
}

StopConditionPtr stop_at(SteadyClock::time_point deadline) {
  return std::make_shared<DeadlineStop>(deadline);
}

StopConditionPtr stop_on_flag(std::shared_ptr<const StopFlag> flag, StopReason reason) {
  return std::make_shared<FlagStop>(std::move(flag), reason);
}

StopConditionPtr stop_when(std::function<StopReason()> predicate) {
  return std::make_shared<PredicateStop>(std::move(predicate));
}

StopConditionPtr stop_any(std::vector<StopConditionPtr> members) {
  return std::make_shared<AnyStop>(std::move(members));
}

}  // namespace tenon
