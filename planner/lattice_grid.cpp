#include "planner/lattice_grid.hpp"

#include "maps/error.hpp"
#include "maps/shape_map.hpp"

namespace swarmbuild {

GridLayout::GridLayout(const Eigen::AlignedBox3i& box) : box_(box) {
  SWARMBUILD_DEMAND(!box.isEmpty() && box.min().z() >= 0, "grid box must be non-empty, z >= 0");
  const Eigen::Vector3i extent = box.max() - box.min() + Eigen::Vector3i::Ones();
  SWARMBUILD_DEMAND(int64_t{extent.x()} * extent.y() * extent.z() <= kMaxBoxCells,
                    "grid box over the supported size");
  // One margin cell on each side in x and y, the ground layer below, one margin layer above.
  origin_ = {box.min().x() - 1, box.min().y() - 1, -1};
  nx_ = extent.x() + 2;
  ny_ = extent.y() + 2;
  nz_ = box.max().z() + 3;
  size_ = nx_ * ny_ * nz_;
  for (int d = 0; d < 6; ++d) {
    const Cell o = kFaceOffsets[d];
    faceStride_[d] = stride(o.x, o.y, o.z);
  }
  for (int p = 0; p < 27; ++p) neighbourhood_[p] = stride(p % 3 - 1, (p / 3) % 3 - 1, p / 9 - 1);
  exterior_.assign(size_, 0);
  for (int32_t i = 0; i < size_; ++i) {
    const Cell c = cell(i);
    exterior_[i] = (c.z >= 0 && !inBox(c)) ? 1 : 0;
  }
}

bool GridLayout::inGrid(Cell c) const {
  return c.x >= origin_.x && c.x < origin_.x + nx_ && c.y >= origin_.y && c.y < origin_.y + ny_ &&
         c.z >= origin_.z && c.z < origin_.z + nz_;
}

bool GridLayout::inBox(Cell c) const { return box_.contains(toVector(c)); }

}  // namespace swarmbuild
