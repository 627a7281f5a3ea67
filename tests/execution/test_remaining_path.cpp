// Where a replan continues along the reference (kernel/src/remaining_path.cpp): from the waypoint nearest
// the chassis walking back from the reference's segment, never back to where the reference started unless
// that is a fixed pose.
#include <gtest/gtest.h>

#include "remaining_path.hpp"

namespace emma::loop {
namespace {

// Waypoints along x, `step` m apart, at t = i s.
Path straight(int n, double step) {
  Path path(n);
  for (int i = 0; i < n; ++i) {
    path[i].base = Pose2{step * i, 0.0, 0.0};
    path[i].t = i;
  }
  return path;
}

TEST(RemainingPath, WalksBackToWhereALaggingChassisIs) {
  const Path path = straight(10, 0.1);
  const Path rest = remaining_path(path, 6, Pose2{0.31, 0.0, 0.0});  // the reference ran 3 waypoints ahead
  ASSERT_FALSE(rest.empty());
  EXPECT_DOUBLE_EQ(rest.front().t, 3.0);
  EXPECT_DOUBLE_EQ(rest.back().t, 9.0);
}

// A chassis pushed sideways, nearest the path's start: the walk stops at waypoint 1.
TEST(RemainingPath, NeverGoesBackToWhereThePathStarted) {
  const Path path = straight(10, 0.1);
  const Path rest = remaining_path(path, 2, Pose2{-0.02, 0.3, 0.0});
  ASSERT_FALSE(rest.empty());
  EXPECT_DOUBLE_EQ(rest.front().t, 1.0);
}

// ... unless the path starts with a fixed pose, which the replan must keep.
TEST(RemainingPath, KeepsAFixedPoseAtTheStart) {
  Path path = straight(10, 0.1);
  path[0].flags |= kWaypointFixed;
  const Path rest = remaining_path(path, 2, Pose2{-0.02, 0.3, 0.0});
  ASSERT_FALSE(rest.empty());
  EXPECT_DOUBLE_EQ(rest.front().t, 0.0);
}

TEST(RemainingPath, ShortPathsKeepTheirEnd) {
  EXPECT_EQ(remaining_path(straight(1, 0.1), 0, Pose2{}).size(), 1u);
  const Path two = remaining_path(straight(2, 0.1), 0, Pose2{-1.0, 0.0, 0.0});
  ASSERT_EQ(two.size(), 1u);
  EXPECT_DOUBLE_EQ(two.front().t, 1.0);
  EXPECT_EQ(remaining_path(straight(5, 0.1), 7, Pose2{}).size(), 4u) << "a segment beyond the end";
}

}  // namespace
}  // namespace emma::loop
