#include "agents/climbable_space.hpp"

#include "maps/error.hpp"
#include "maps/shape_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <deque>

namespace swarmbuild {

ClimbableSpace::ClimbableSpace(const WorkArea& area)
    : area_(area),
      origin_{area.min().x - 1, area.min().y - 1, -1},
      nx_(area.max().x - area.min().x + 3),
      ny_(area.max().y - area.min().y + 3),
      nz_(area.max().z + 3) {
  const int64_t cells = int64_t{nx_} * ny_ * nz_;
  if (cells > kMaxBoxCells) {
    throw Error(fmt::format("work area {}..{}: {} cells with its border, more than the {} allowed",
                            toString(area.min()), toString(area.max()), cells, kMaxBoxCells));
  }
  state_.assign(static_cast<std::size_t>(cells), 0);
  support_.assign(static_cast<std::size_t>(cells), 0);
  for (int32_t z = area.min().z; z <= area.max().z; ++z) {
    for (int32_t y = area.min().y; y <= area.max().y; ++y) {
      for (int32_t x = area.min().x; x <= area.max().x; ++x) state_[index({x, y, z})] |= kInside;
    }
  }
  // The ground, endless, supports the whole z == 0 layer: nine ground cells under each.
  const std::ptrdiff_t layer = std::ptrdiff_t{nx_} * ny_;
  std::fill_n(support_.begin() + layer, layer, uint8_t{9});
}

ClimbableSpace::ClimbableSpace(const WorkArea& area, std::span<const Cell> cubes)
    : ClimbableSpace(area) {
  for (const Cell& c : cubes) setCube(c);
}

void ClimbableSpace::setCube(Cell c, bool present) {
  SWARMBUILD_DEMAND(area_.contains(c), "cube " + toString(c) + " outside the work area");
  const int32_t i = index(c);
  SWARMBUILD_DEMAND((state_[i] & kRobot) == 0, "cube " + toString(c) + " on a robot");
  if (((state_[i] & kCube) != 0) == present) return;
  state_[i] = static_cast<uint8_t>(present ? state_[i] | kCube : state_[i] & ~kCube);
  // Inside the work area every 26-neighbour lies in the grid (the border).
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        uint8_t& count = support_[i + dx + nx_ * (dy + ny_ * dz)];
        count = static_cast<uint8_t>(present ? count + 1 : count - 1);
      }
    }
  }
  ++structureVersion_;
}

void ClimbableSpace::setRobot(Cell c, bool present) {
  SWARMBUILD_DEMAND(area_.contains(c), "robot " + toString(c) + " outside the work area");
  const int32_t i = index(c);
  if (present) {
    SWARMBUILD_DEMAND((state_[i] & kCube) == 0, "robot " + toString(c) + " on a cube");
    SWARMBUILD_DEMAND((state_[i] & kRobot) == 0, "two robots in cell " + toString(c));
    state_[i] |= kRobot;
    ++robotCount_;
  } else {
    SWARMBUILD_DEMAND((state_[i] & kRobot) != 0, "no robot to remove at " + toString(c));
    state_[i] = static_cast<uint8_t>(state_[i] & ~kRobot);
    --robotCount_;
  }
}

std::vector<Cell> ClimbableSpace::freeCells(std::optional<Cell> self) const {
  if (climbableVersion_ != structureVersion_) {
    climbable_.clear();
    const Cell lo = area_.min(), hi = area_.max();
    for (int32_t x = lo.x; x <= hi.x; ++x) {
      for (int32_t y = lo.y; y <= hi.y; ++y) {
        for (int32_t z = lo.z; z <= hi.z; ++z) {
          const int32_t i = index({x, y, z});
          if ((state_[i] & (kInside | kCube)) == kInside && support_[i] != 0) {
            climbable_.push_back({x, y, z});
          }
        }
      }
    }
    climbableVersion_ = structureVersion_;
  }
  std::vector<Cell> cells;
  cells.reserve(climbable_.size());
  for (const Cell& c : climbable_) {
    if ((state_[index(c)] & kRobot) == 0 || (self && *self == c)) cells.push_back(c);
  }
  return cells;
}

bool isSegmentFree(const ClimbableSpace& space, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   std::optional<Cell> self) {
  constexpr double kLimit = 1 << 30;
  if (!a.allFinite() || !b.allFinite() || a.cwiseAbs().maxCoeff() > kLimit ||
      b.cwiseAbs().maxCoeff() > kLimit) {
    return false;
  }
  return forEachCellTouched(a, b, [&](Cell c, double) { return space.isFree(c, self); });
}

bool isFaceConnected(std::span<const Cell> route) {
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Cell d = route[i] - route[i - 1];
    if (std::abs(d.x) + std::abs(d.y) + std::abs(d.z) != 1) return false;
  }
  return true;
}

std::vector<Cell> shortestClimbableRoute(const ClimbableSpace& space, Cell start, Cell goal) {
  if (!space.isFree(start, start) || !space.isFree(goal, start)) return {};
  if (start == goal) return {start};
  const WorkArea& area = space.area();
  const Cell lo = area.min();
  const int64_t nx = area.max().x - lo.x + 1, ny = area.max().y - lo.y + 1;
  const auto at = [&](Cell c) {
    return static_cast<std::size_t>((c.x - lo.x) + nx * ((c.y - lo.y) + ny * (c.z - lo.z)));
  };
  // Face direction (kFaceOffsets index) that first reached each cell; 6: the start; 7: unseen.
  std::vector<uint8_t> from(static_cast<std::size_t>(area.cellCount()), 7);
  std::deque<Cell> queue{start};
  from[at(start)] = 6;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    for (uint8_t d = 0; d < 6; ++d) {
      const Cell n = c + kFaceOffsets[d];
      if (!space.isFree(n, start) || from[at(n)] != 7) continue;
      from[at(n)] = d;
      if (n == goal) {
        std::vector<Cell> route{goal};
        for (Cell back = goal; back != start;) {
          back = back - kFaceOffsets[from[at(back)]];
          route.push_back(back);
        }
        std::reverse(route.begin(), route.end());
        return route;
      }
      queue.push_back(n);
    }
  }
  return {};
}

bool routeExists(const ClimbableSpace& space, Cell start, Cell goal) {
  return !shortestClimbableRoute(space, start, goal).empty();
}

bool routeStillFree(const ClimbableSpace& space, std::span<const Cell> route, std::size_t from,
                    Cell self) {
  if (from >= route.size()) return true;
  const std::span<const Cell> rest = route.subspan(from);
  if (!isFaceConnected(rest)) return false;
  return std::all_of(rest.begin(), rest.end(), [&](Cell c) { return space.isFree(c, self); });
}

}  // namespace swarmbuild
