// Tests of node/net/area_of_interest.hpp: the cell-to-group mapping against its rules (one group
// per cell of a block, neighbours apart, a block apart the same), the cells within reach against
// a brute-force search by another distance formula, and the hysteresis of the groups held.

#include "node/net/area_of_interest.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <vector>

namespace disnode::node {
namespace {

config::AreaOfInterest area(double cell_m, double radius_m, double margin_m, int prefix) {
  return {.cell_m = cell_m,
          .radius_m = radius_m,
          .margin_m = margin_m,
          .first_group = 0xEF020000,
          .prefix_length = prefix};
}

TEST(CellGroups, OneBlockHoldsEachGroupOnceAndTilesTheWorld) {
  for (const int prefix : {16, 17, 30, 32}) {
    SCOPED_TRACE(prefix);
    const config::AreaOfInterest a = area(10000, 0, 0, prefix);
    const CellGroups cells(a);
    const auto count = static_cast<std::int64_t>(a.group_count());
    // the block: rows x columns cells with rows = columns or 2 columns
    std::int64_t rows = 1;
    while (rows * rows < count) rows *= 2;
    const std::int64_t columns = count / rows;
    std::set<std::uint32_t> seen;
    for (std::int64_t n = -3; n < rows - 3; ++n) {
      for (std::int64_t e = 5; e < columns + 5; ++e) {
        const std::uint32_t g = cells.group_of({n, e});
        EXPECT_GE(g, a.first_group);
        EXPECT_LT(g - a.first_group, a.group_count());
        seen.insert(g);
        // a block away, north or east or both, the same group
        EXPECT_EQ(cells.group_of({n + rows, e}), g);
        EXPECT_EQ(cells.group_of({n - rows, e - columns}), g);
        // a neighbour has another, unless the block is too small to give it one
        if (columns > 1) {
          EXPECT_NE(cells.group_of({n, e + 1}), g);
        }
        if (rows > 1) {
          EXPECT_NE(cells.group_of({n + 1, e}), g);
        }
      }
    }
    EXPECT_EQ(static_cast<std::int64_t>(seen.size()), count);
  }
}

TEST(CellGroups, TheCellOfAPointIsTheSquareItIsIn) {
  const CellGroups cells(area(10000, 0, 0, 16));
  EXPECT_EQ(cells.cell_of({0, 0, -1000}), (Cell{0, 0}));
  EXPECT_EQ(cells.cell_of({9999.9, 10000, 0}), (Cell{0, 1}));
  EXPECT_EQ(cells.cell_of({-0.1, -25000, 0}), (Cell{-1, -3}));
}

TEST(CellGroups, CellsWithinReachAreThoseABruteForceSearchFinds) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> place(-60000, 60000), reach(0, 35000);
  const CellGroups cells(area(10000, 0, 0, 16));
  std::vector<Cell> found;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p(place(random), place(random), -1000);
    const double r = reach(random);
    cells.cells_within(p, r, found);
    // every cell of a wide box whose nearest point (the point clamped into its square) is
    // within r
    std::vector<Cell> expected;
    for (std::int64_t n = -12; n <= 12; ++n) {
      for (std::int64_t e = -12; e <= 12; ++e) {
        const double south = 10000.0 * static_cast<double>(n);
        const double west = 10000.0 * static_cast<double>(e);
        const double nx = std::clamp(p.x(), south, south + 10000);
        const double ny = std::clamp(p.y(), west, west + 10000);
        if (std::hypot(p.x() - nx, p.y() - ny) <= r) expected.push_back({n, e});
      }
    }
    const auto order = [](const Cell& a, const Cell& b) {
      return std::pair(a.north, a.east) < std::pair(b.north, b.east);
    };
    std::sort(found.begin(), found.end(), order);
    std::sort(expected.begin(), expected.end(), order);
    EXPECT_EQ(found, expected) << p.transpose() << " r " << r;
  }
}

TEST(CellGroups, AReachOverAWholeBlockTakesEveryGroupOfIt) {
  const config::AreaOfInterest a = area(10000, 0, 0, 30);  // 4 groups: 2 x 2 cells
  const CellGroups cells(a);
  std::vector<Cell> found;
  cells.cells_within({5000, 5000, 0}, 50000, found);
  std::set<std::uint32_t> groups;
  for (const Cell& c : found) groups.insert(cells.group_of(c));
  EXPECT_EQ(groups.size(), 4u);
  EXPECT_LE(found.size(), 4u);
}

TEST(Interest, JoinsWhatComesWithinTheRadiusAndLeavesOnlyBeyondTheMargin) {
  // 10 km cells, 20 km radius, 2 km margin; an aircraft flying north from the origin
  const config::AreaOfInterest a = area(10000, 20000, 2000, 16);
  Interest interest(a);
  std::vector<std::uint32_t> join, leave;
  const std::vector<Eigen::Vector3d> start = {{5000, 5000, -1000}};
  interest.update(start, join, leave);
  // within 20 km of the middle of cell (0, 0): the 5 x 5 cells around it but the four corners
  EXPECT_EQ(join.size(), 21u);
  EXPECT_TRUE(leave.empty());
  EXPECT_EQ(interest.held(), join);

  // cell (-2, 0) (x -20..-10 km) is 15 km south of the start; it is held until the aircraft is
  // more than 22 km north of its northern edge, x > 12 km, and not at x = 11.9 km
  const std::uint32_t south = interest.cells().group_of({-2, 0});
  ASSERT_TRUE(std::binary_search(interest.held().begin(), interest.held().end(), south));
  const std::vector<Eigen::Vector3d> near_margin = {{11900, 5000, -1000}};
  interest.update(near_margin, join, leave);
  EXPECT_TRUE(std::binary_search(interest.held().begin(), interest.held().end(), south));
  EXPECT_EQ(std::count(leave.begin(), leave.end(), south), 0);
  const std::vector<Eigen::Vector3d> past_margin = {{12100, 5000, -1000}};
  interest.update(past_margin, join, leave);
  EXPECT_EQ(std::count(leave.begin(), leave.end(), south), 1);
  EXPECT_FALSE(std::binary_search(interest.held().begin(), interest.held().end(), south));
}

TEST(Interest, AnAircraftWeavingAlongACellEdgeNeitherJoinsNorLeavesAgain) {
  const config::AreaOfInterest a = area(10000, 20000, 2000, 16);
  Interest interest(a);
  std::vector<std::uint32_t> join, leave;
  // 900 m either side of the edge x = 10 km (a swing under the margin), flying east: a group
  // may be joined as the aircraft comes near its cell, but none is left, and none joined twice
  std::multiset<std::uint32_t> joined;
  std::size_t left = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::vector<Eigen::Vector3d> at = {
        {10000 + 900 * std::sin(0.05 * k), 5000 + 1.0 * k, -1000}};
    interest.update(at, join, leave);
    joined.insert(join.begin(), join.end());
    left += leave.size();
  }
  EXPECT_EQ(left, 0u);
  for (const std::uint32_t g : joined) EXPECT_EQ(joined.count(g), 1u) << g;
}

// An aircraft crossing the world at 250 m/s, judged every 0.5 s as the node does: flying due
// north it enters a new row of cells every 40 s (10 km) and leaves one behind, five groups each
// way with the defaults (the rows 2 cells away are 5 wide at the radius, the corners falling
// out): 7.5 joins and 7.5 leaves a minute. In any other direction about the same: the disc of
// interest sweeps the same area a minute whichever way it goes.
TEST(Interest, CrossingTheWorldAt250MetresASecondJoinsAndLeavesAtTheRateTheGeometryGives) {
  const config::AreaOfInterest a = area(10000, 20000, 2000, 16);
  const auto per_minute = [&](const Eigen::Vector3d& direction) {
    Interest interest(a);
    std::vector<std::uint32_t> join, leave;
    std::size_t joins = 0, leaves = 0;
    const double minutes = 20;
    for (int k = 0; k <= minutes * 120; ++k) {
      const std::vector<Eigen::Vector3d> at = {Eigen::Vector3d(5000, 5000, -1000) +
                                               direction.normalized() * 250 * 0.5 * k};
      interest.update(at, join, leave);
      if (k > 0) {
        joins += join.size();
        leaves += leave.size();
      }
    }
    return std::pair(static_cast<double>(joins) / minutes, static_cast<double>(leaves) / minutes);
  };
  const auto [north_joins, north_leaves] = per_minute({1, 0, 0});
  EXPECT_NEAR(north_joins, 7.5, 0.5);
  EXPECT_NEAR(north_leaves, 7.5, 0.5);
  const auto [diagonal_joins, diagonal_leaves] = per_minute({1, 1, 0});
  EXPECT_NEAR(diagonal_joins, north_joins, 0.15 * north_joins);
  EXPECT_NEAR(diagonal_joins, diagonal_leaves, 0.5);
  std::printf("joins/leaves a minute at 250 m/s: north %.2f/%.2f, north-east %.2f/%.2f\n",
              north_joins, north_leaves, diagonal_joins, diagonal_leaves);
}

}  // namespace
}  // namespace disnode::node
