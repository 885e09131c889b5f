#pragma once
// Area of interest: which multicast group carries the Entity State PDUs of an aircraft where it
// is, and which groups a node holds for its own aircraft. The world is cut into square cells of
// the exercise's tangent plane (north, east), numbered from the origin; the block of groups is a
// square (or, for an odd count of address bits, a 2:1 rectangle) of cells laid over the world
// again and again, so that neighbouring cells always have groups of their own and cells one
// block apart share one. docs/area-of-interest.md has the mapping and the numbers.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "config/exercise.hpp"

namespace disnode::node {

// How often a node judges the groups of its area of interest again, s: an aircraft at 250 m/s
// moves 125 m meanwhile, against a margin of kilometres.
inline constexpr double kInterestPeriodS = 0.5;

// A cell: floor(x_n / cell_m), floor(y_e / cell_m).
struct Cell {
  std::int64_t north = 0, east = 0;
  bool operator==(const Cell&) const = default;
};

// A group's dotted form, "239.2.0.17" (host order in).
std::string group_text(std::uint32_t group);

class CellGroups {
 public:
  explicit CellGroups(const config::AreaOfInterest& area);

  // The cell of a point of the tangent plane (NED, m; the height does not count).
  Cell cell_of(const Eigen::Vector3d& position_ned_m) const;

  // The group of a cell: an IPv4 address in host order, inside the block.
  std::uint32_t group_of(const Cell& cell) const;

  // The cells whose square comes within radius_m of the point (horizontally), into `cells`
  // (cleared first).
  void cells_within(const Eigen::Vector3d& position_ned_m, double radius_m,
                    std::vector<Cell>& cells) const;

  const config::AreaOfInterest& area() const { return area_; }

 private:
  config::AreaOfInterest area_;
  std::int64_t rows_ = 1, columns_ = 1;  // cells of the block: north by east
};

// The groups a node holds for its aircraft: those of every cell within the radius of one of them,
// and of the cells it already held while they stay within radius + margin (so that an aircraft
// flying along a cell's edge does not join and leave its group over and over).
class Interest {
 public:
  explicit Interest(const config::AreaOfInterest& area) : cells_(area) {}

  // The groups for aircraft at these positions (NED): what to join and what to leave (each
  // sorted, cleared first); held() is the groups afterwards.
  void update(std::span<const Eigen::Vector3d> positions_ned_m, std::vector<std::uint32_t>& join,
              std::vector<std::uint32_t>& leave);

  // Takes a group off the held ones (the kernel refused it): the next update() joins it again.
  void forget(std::uint32_t group);

  // The groups held, sorted.
  const std::vector<std::uint32_t>& held() const { return held_; }
  const CellGroups& cells() const { return cells_; }

 private:
  // the groups of the cells within radius_m of any of the positions, sorted, unique
  void groups_within(std::span<const Eigen::Vector3d> positions_ned_m, double radius_m,
                     std::vector<std::uint32_t>& groups);

  CellGroups cells_;
  std::vector<std::uint32_t> held_;
  std::vector<std::uint32_t> wanted_, kept_, next_;  // reused
  std::vector<Cell> scratch_;
};

}  // namespace disnode::node
