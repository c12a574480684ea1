#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tenon/core/error.h"
#include "tenon/core/ids.h"
#include "tenon/core/math.h"
#include "tenon/core/parallel.h"
#include "tenon/core/random.h"
#include "tenon/core/stop.h"
#include "tenon/core/text.h"

namespace tenon {
namespace {

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  int differing = 0;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    if (x != c.next()) ++differing;
  }
  EXPECT_GT(differing, 95);
}

TEST(Rng, UniformStaysInRangeAndCoversIt) {
  Rng rng(7);
  double low = 1.0, high = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    low = std::min(low, u);
    high = std::max(high, u);
  }
  EXPECT_LT(low, 0.01);
  EXPECT_GT(high, 0.99);
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 5000; ++i) ++counts[rng.below(5)];
  for (int c : counts) EXPECT_NEAR(c, 1000, 150);
}

TEST(Math, WrapAngleMapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5 - 4 * kPi), 0.5, 1e-12);
}

TEST(Math, RpyMatchesUrdfConvention) {
  const Mat3 r = rot_rpy(0.1, 0.2, 0.3);
  const Mat3 expected = rot_z(0.3) * rot_y(0.2) * rot_x(0.1);
  EXPECT_TRUE(r.isApprox(expected, 1e-12));
  const Pose X = make_pose_xyz_rpy(1, 2, 3, 0, 0, kPi / 2);
  EXPECT_TRUE((X * Vec3(1, 0, 0)).isApprox(Vec3(1, 3, 3), 1e-12));
}

TEST(Math, SampleCountInRangeConvertsExactly) {
  EXPECT_EQ(checked_sample_count(0.0, 0.0, 0.1, 10, "x"), 0);
  EXPECT_EQ(checked_sample_count(std::floor(0.3 / 0.1) + 1, 0.3, 0.1, 10, "x"), 3);
  EXPECT_EQ(checked_sample_count(10.0, 1.0, 0.1, 10, "x"), 10);
  EXPECT_EQ(checked_sample_count(kMaxSamplesPerAxis, 1.0, 1e-7, kMaxSamplesPerAxis, "x"),
            kMaxSamplesPerAxis);
}

std::string refusal(double count, double extent, double step, int cap) {
  try {
    (void)checked_sample_count(count, extent, step, cap, "grasp_step (m), along a face");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    return e.what();
  }
  ADD_FAILURE() << "count " << count << " was not refused";
  return {};
}

TEST(Math, SampleCountBeyondTheCapOrNotFiniteIsRefusedWithTheField) {
  const std::string over = refusal(11.0, 1.1, 0.1, 10);
  EXPECT_NE(over.find("grasp_step (m), along a face: 1.1 at a step of 0.1 needs 11 samples, "
                      "more than the 10 allowed"),
            std::string::npos)
      << over;
  // Far beyond int: converting these is undefined behaviour, so they must never get that far.
  EXPECT_NE(refusal(1e300, 1.0, 1e-300, kMaxSamplesPerAxis).find("1e+300 samples"),
            std::string::npos);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(refusal(inf, inf, 0.1, 10).find("not a finite number (inf)"), std::string::npos);
  EXPECT_NE(refusal(std::nan(""), inf, inf, 10).find("not a finite number"), std::string::npos);
  EXPECT_NE(refusal(-1.0, -0.1, 0.1, 10).find("negative"), std::string::npos);
}

TEST(Stop, DeadlineFlagAndAnyCompose) {
  auto flag = std::make_shared<StopFlag>();
  auto never = stop_never();
  auto expired = stop_after(0.0);
  EXPECT_EQ(never->check(), StopReason::kNone);
  EXPECT_EQ(expired->check(), StopReason::kTimeLimit);
  auto on_flag = stop_on_flag(flag);
  auto any = stop_any({never, on_flag});
  EXPECT_FALSE(any->should_stop());
  std::thread other([&] { flag->request(); });
  other.join();
  EXPECT_EQ(any->check(), StopReason::kInterrupt);
  EXPECT_EQ(stop_any({expired, on_flag})->check(), StopReason::kTimeLimit);
}

// 9.3e9 s is past the 64-bit nanosecond clock's end: converted as is, the deadline would wrap into
// the past and stop at once.
TEST(Stop, ALimitBeyondTheClocksRangeNeverStops) {
  for (const double seconds : {9.3e9, 1e18, 1e300, std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(stop_after(seconds)->check(), StopReason::kNone) << seconds;
  }
  EXPECT_EQ(stop_after(3600.0)->check(), StopReason::kNone);
  EXPECT_EQ(stop_after(-1.0)->check(), StopReason::kTimeLimit);
  EXPECT_EQ(stop_after(std::numeric_limits<double>::quiet_NaN())->check(), StopReason::kTimeLimit);
}

TEST(Errors, InputErrorNamesFileLineAndIsOfKindInput) {
  const InputError error({"chair.yaml", 12, 5}, "unknown part 'sead'");
  EXPECT_STREQ(error.what(), "chair.yaml:12:5: unknown part 'sead'");
  EXPECT_EQ(error.kind(), ErrorKind::kInput);
}

TEST(Ids, DistinctKindsAndOrdering) {
  PartId a(3), b(4);
  EXPECT_LT(a, b);
  EXPECT_FALSE(PartId().valid());
  static_assert(!std::is_convertible_v<PartId, OperationId>);
  static_assert(!std::is_convertible_v<int, PartId>);
}

TEST(Ids, PositionsOfDifferentThingsDoNotMix) {
  static_assert(!std::is_convertible_v<InputIndex, SlotIndex>);
  static_assert(!std::is_convertible_v<SlotIndex, CandidateIndex>);
  static_assert(!std::is_convertible_v<CandidateIndex, InputIndex>);
  static_assert(!std::is_convertible_v<std::size_t, InputIndex>);
  EXPECT_EQ(InputIndex(std::size_t{2}).index(), 2u);
  EXPECT_FALSE(SlotIndex().valid());
}

TEST(Parallel, EveryIndexRunsOnceWhateverTheThreadCount) {
  for (const int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> runs(1000);
    run_parallel(runs.size(), threads, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < runs.size(); ++i) {
      ASSERT_EQ(runs[i].load(), 1) << "index " << i << " with " << threads << " threads";
    }
  }
  run_parallel(0, 4, [](std::size_t) { FAIL() << "no task to run"; });
}

TEST(Parallel, ATasksExceptionReachesTheCallerAfterEveryThreadStopped) {
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> started{0};
    EXPECT_THROW(run_parallel(10000, threads,
                              [&](std::size_t i) {
                                ++started;
                                if (i == 3) throw std::runtime_error("task 3 failed");
                                // Long enough that the other threads cannot run them all while
                                // the exception is thrown.
                                std::this_thread::sleep_for(std::chrono::microseconds(50));
                              }),
                 std::runtime_error);
    // The tasks after the failure are skipped (those already under way finish).
    if (threads == 1) {
      EXPECT_EQ(started.load(), 4);
    } else {
      EXPECT_LT(started.load(), 10000) << threads << " threads";
    }
  }
  EXPECT_GE(thread_count(0), 1);
  EXPECT_EQ(thread_count(3), 3);
}

}  // namespace
}  // namespace tenon

TEST(MessageText, QuotesJoinsAndShowsNumbersAtFullPrecision) {
  EXPECT_EQ(tenon::in_quotes("side_a"), "'side_a'");
  EXPECT_EQ(tenon::join({"anytime", "naive"}), "anytime, naive");
  EXPECT_EQ(tenon::join({}), "(none)");
  EXPECT_EQ(tenon::number_text(0.1), "0.10000000000000001");
  EXPECT_EQ(tenon::number_text(-2.0), "-2");
}
