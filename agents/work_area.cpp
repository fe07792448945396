#include "agents/work_area.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

namespace swarmbuild {

void WorkAreaConfig::validate() const {
  if (margin < 0 || margin > 1024) {
    throw Error(fmt::format("WorkAreaConfig.margin {}: expected 0 to 1024 cells", margin));
  }
  if (headroom < 1 || headroom > 1024) {
    throw Error(fmt::format("WorkAreaConfig.headroom {}: expected 1 to 1024 cells", headroom));
  }
}

WorkArea::WorkArea(Cell min, Cell max) : min_(min), max_(max) {
  if (min.z != 0) {
    throw Error(fmt::format("work area {}..{}: the lowest layer must be z = 0", toString(min),
                            toString(max)));
  }
  const int64_t extents[3] = {int64_t{max.x} - min.x, int64_t{max.y} - min.y,
                              int64_t{max.z} - min.z};
  for (int64_t extent : extents) {
    if (extent < 0 || extent >= kMaxExtent) {
      throw Error(fmt::format("work area {}..{}: expected min <= max and extents below {} cells",
                              toString(min), toString(max), kMaxExtent));
    }
  }
}

WorkArea WorkArea::around(const ShapeMap& target, const WorkAreaConfig& config) {
  config.validate();
  if (target.empty())
    throw Error(fmt::format("{}: no work area around an empty target", target.source()));
  const Eigen::Vector3i lo = target.bounds().min();
  const Eigen::Vector3i hi = target.bounds().max();
  return WorkArea({lo.x() - config.margin, lo.y() - config.margin, 0},
                  {hi.x() + config.margin, hi.y() + config.margin, hi.z() + config.headroom});
}

int64_t WorkArea::cellCount() const {
  return (int64_t{max_.x} - min_.x + 1) * (int64_t{max_.y} - min_.y + 1) *
         (int64_t{max_.z} - min_.z + 1);
}

std::vector<Cell> WorkArea::rimGroundCells() const {
  std::vector<Cell> rim;
  for (int32_t x = min_.x; x <= max_.x; ++x) {
    for (int32_t y = min_.y; y <= max_.y; ++y) {
      if (x == min_.x || x == max_.x || y == min_.y || y == max_.y) rim.push_back({x, y, 0});
    }
  }
  return rim;
}

}  // namespace swarmbuild
