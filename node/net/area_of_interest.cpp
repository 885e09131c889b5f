#include "node/net/area_of_interest.hpp"

#include <boost/asio/ip/address_v4.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace disnode::node {

namespace {

// x mod n in 0..n-1, for negative x too
std::int64_t wrapped(std::int64_t x, std::int64_t n) {
  const std::int64_t r = x % n;
  return r < 0 ? r + n : r;
}

void sort_unique(std::vector<std::uint32_t>& groups) {
  std::sort(groups.begin(), groups.end());
  groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
}

}  // namespace

std::string group_text(std::uint32_t group) {
  return boost::asio::ip::address_v4(group).to_string();
}

CellGroups::CellGroups(const config::AreaOfInterest& area) : area_(area) {
  // the block's address bits split between north (the extra one, if odd) and east
  const int bits = 32 - area.prefix_length;
  rows_ = std::int64_t{1} << ((bits + 1) / 2);
  columns_ = std::int64_t{1} << (bits / 2);
}

Cell CellGroups::cell_of(const Eigen::Vector3d& position_ned_m) const {
  return {static_cast<std::int64_t>(std::floor(position_ned_m.x() / area_.cell_m)),
          static_cast<std::int64_t>(std::floor(position_ned_m.y() / area_.cell_m))};
}

std::uint32_t CellGroups::group_of(const Cell& cell) const {
  return area_.first_group + static_cast<std::uint32_t>(wrapped(cell.north, rows_) * columns_ +
                                                        wrapped(cell.east, columns_));
}

void CellGroups::cells_within(const Eigen::Vector3d& position_ned_m, double radius_m,
                              std::vector<Cell>& cells) const {
  cells.clear();
  const double c = area_.cell_m, x = position_ned_m.x(), y = position_ned_m.y();
  const Cell low = cell_of({x - radius_m, y - radius_m, 0});
  Cell high = cell_of({x + radius_m, y + radius_m, 0});
  // a reach over a whole block takes every row (or column) of it: every group there, no test
  const bool all_rows = high.north - low.north + 1 >= rows_;
  const bool all_columns = high.east - low.east + 1 >= columns_;
  if (all_rows) high.north = low.north + rows_ - 1;
  if (all_columns) high.east = low.east + columns_ - 1;
  for (std::int64_t n = low.north; n <= high.north; ++n) {
    // from the point to the cell's square, north and east
    const double dx =
        std::max({static_cast<double>(n) * c - x, 0.0, x - static_cast<double>(n + 1) * c});
    for (std::int64_t e = low.east; e <= high.east; ++e) {
      const double dy =
          std::max({static_cast<double>(e) * c - y, 0.0, y - static_cast<double>(e + 1) * c});
      if (all_rows || all_columns || dx * dx + dy * dy <= radius_m * radius_m) {
        cells.push_back({n, e});
      }
    }
  }
}

void Interest::groups_within(std::span<const Eigen::Vector3d> positions_ned_m, double radius_m,
                             std::vector<std::uint32_t>& groups) {
  groups.clear();
  for (const Eigen::Vector3d& p : positions_ned_m) {
    cells_.cells_within(p, radius_m, scratch_);
    for (const Cell& cell : scratch_) groups.push_back(cells_.group_of(cell));
  }
  sort_unique(groups);
}

void Interest::update(std::span<const Eigen::Vector3d> positions_ned_m,
                      std::vector<std::uint32_t>& join, std::vector<std::uint32_t>& leave) {
  const config::AreaOfInterest& area = cells_.area();
  groups_within(positions_ned_m, area.radius_m, wanted_);
  groups_within(positions_ned_m, area.radius_m + area.margin_m, kept_);
  // held next: those wanted, and those held that are still within reach of the margin
  next_.clear();
  std::set_intersection(held_.begin(), held_.end(), kept_.begin(), kept_.end(),
                        std::back_inserter(next_));
  next_.insert(next_.end(), wanted_.begin(), wanted_.end());
  sort_unique(next_);
  join.clear();
  leave.clear();
  std::set_difference(next_.begin(), next_.end(), held_.begin(), held_.end(),
                      std::back_inserter(join));
  std::set_difference(held_.begin(), held_.end(), next_.begin(), next_.end(),
                      std::back_inserter(leave));
  std::swap(held_, next_);
}

void Interest::forget(std::uint32_t group) {
  const auto at = std::lower_bound(held_.begin(), held_.end(), group);
  if (at != held_.end() && *at == group) held_.erase(at);
}

}  // namespace disnode::node
