#include "sim/pick/hand_sensing.h"

#include "sim/pick/hold_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace binpick::sim {
namespace {

// Converts to double and to nothing else (no int, no pointer, no enum).
struct OnlyDouble {
  template <typename T, typename = std::enable_if_t<std::is_same_v<T, double>>>
  operator T() const {  // NOLINT(google-explicit-constructor): the point of the type.
    return 0.0;
  }
};

template <typename T, std::size_t... I>
constexpr auto BracedFromDoubles(std::index_sequence<I...>)
    -> decltype(T{(static_cast<void>(I), OnlyDouble{})...}, true) {
  return true;
}
template <typename T>
constexpr bool BracedFromDoubles(...) {
  return false;
}

// T is made of doubles and nothing else: its size is a whole number of doubles and it
// can be brace-initialised (nested aggregates flattened) from that many values that
// convert only to double. A body id, an index, a pointer or a handle among its members
// fails one or the other.
template <typename T>
constexpr bool OnlyDoubles() {
  return std::is_aggregate_v<T> && sizeof(T) % sizeof(double) == 0 &&
         BracedFromDoubles<T>(std::make_index_sequence<sizeof(T) / sizeof(double)>{});
}

struct WithBodyId {
  double z;
  int body;
};
struct WithPointer {
  double z;
  const void* scene;
};

TEST(HandSensingTest, TheCheckRejectsTypesCarryingIdsOrHandles) {
  static_assert(OnlyDoubles<ContactSensing>());
  static_assert(!OnlyDoubles<WithBodyId>());
  static_assert(!OnlyDoubles<WithPointer>());
}

TEST(HandSensingTest, DecisionInputsCarryNoIds) {
  static_assert(OnlyDoubles<HandSensing>());
  static_assert(OnlyDoubles<LandingPlan>());
  static_assert(OnlyDoubles<OriginReading>());
  static_assert(OnlyDoubles<HoldGrip>());
  static_assert(OnlyDoubles<HoldReading>());
  // The decisions see those and nothing else.
  static_assert(std::is_same_v<decltype(&Touches), bool (*)(const HandSensing&)>);
  static_assert(std::is_same_v<decltype(&HighestContactZ), double (*)(const HandSensing&)>);
  static_assert(std::is_same_v<decltype(&JudgeLanding),
                               LandingVerdict (*)(const HandSensing&, const LandingPlan&)>);
  static_assert(std::is_same_v<decltype(&OriginAboveFloor), bool (*)(const OriginReading&)>);
}

HandSensing FingerTouchingAt(int finger, double z) {
  HandSensing hand;
  hand.fingers[static_cast<std::size_t>(finger)] = {2.0, z, z - 0.001};
  return hand;
}

TEST(HandSensingTest, NothingFeltIsNoTouch) {
  const HandSensing hand;
  EXPECT_FALSE(Touches(hand));
  EXPECT_TRUE(std::isnan(HighestContactZ(hand)));
  EXPECT_EQ(JudgeLanding(hand, {0.03, 0.005}), LandingVerdict::kClose);
}

TEST(HandSensingTest, LandingAtTheContactsHeightCloses) {
  const LandingPlan plan{0.03, kLandingHeightTolerance};
  for (int finger = 0; finger < 2; ++finger) {
    EXPECT_TRUE(Touches(FingerTouchingAt(finger, 0.03)));
    EXPECT_EQ(JudgeLanding(FingerTouchingAt(finger, 0.03), plan), LandingVerdict::kClose);
    EXPECT_EQ(JudgeLanding(FingerTouchingAt(finger, 0.034), plan), LandingVerdict::kClose);
    EXPECT_EQ(JudgeLanding(FingerTouchingAt(finger, 0.0), plan), LandingVerdict::kClose);
  }
}

TEST(HandSensingTest, LandingWellAboveTheContactsAborts) {
  const LandingPlan plan{0.03, kLandingHeightTolerance};
  EXPECT_EQ(JudgeLanding(FingerTouchingAt(0, 0.036), plan), LandingVerdict::kAbort);
  EXPECT_EQ(JudgeLanding(FingerTouchingAt(1, 0.08), plan), LandingVerdict::kAbort);
  // The highest contact decides: one finger low, the other on something high.
  HandSensing hand = FingerTouchingAt(0, 0.02);
  hand.fingers[1] = {1.0, 0.07, 0.07};
  EXPECT_DOUBLE_EQ(HighestContactZ(hand), 0.07);
  EXPECT_EQ(JudgeLanding(hand, plan), LandingVerdict::kAbort);
  // The palm touching anything during the descent is far above the fingertips.
  HandSensing palm;
  palm.palm = {5.0, 0.09, 0.09};
  EXPECT_TRUE(Touches(palm));
  EXPECT_EQ(JudgeLanding(palm, plan), LandingVerdict::kAbort);
}

TEST(HandSensingTest, OriginWithinTheFloorsNoiseIsNoWorkpiece) {
  EXPECT_FALSE(OriginAboveFloor({0.002, 0.0, 0.001}));
  EXPECT_FALSE(OriginAboveFloor({0.004, 0.0, 0.001}));
  EXPECT_TRUE(OriginAboveFloor({0.0041, 0.0, 0.001}));
  EXPECT_TRUE(OriginAboveFloor({0.12, 0.1, 0.001}));
  EXPECT_FALSE(OriginAboveFloor({0.102, 0.1, 0.001}));
  EXPECT_NE(OriginOnFloorReason({0.002, 0.0, 0.001}).find("z = 0.0020 m"), std::string::npos);
}

}  // namespace
}  // namespace binpick::sim
