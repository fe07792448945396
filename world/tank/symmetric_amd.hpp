#pragma once

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

namespace swarmbuild::tank {

/// Eigen's approximate minimum degree ordering, for the full, structurally symmetric matrix
/// (both triangles stored, inner indices sorted) that SimplicialLDLT hands its ordering: the
/// same permutation as Eigen::AMDOrdering, without the pattern of A^T + A that AMDOrdering
/// builds first (for such a matrix, A's own pattern). An ordering type for SimplicialLDLT.
template <typename StorageIndex>
struct SymmetricAmdOrdering {
  using PermutationType = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, StorageIndex>;

  void operator()(const Eigen::SparseMatrix<double, Eigen::ColMajor, StorageIndex>& mat,
                  PermutationType& perm) const {
    // minimum_degree_ordering works in its argument's storage: a copy.
    Eigen::SparseMatrix<double, Eigen::ColMajor, StorageIndex> pattern = mat;
    Eigen::internal::minimum_degree_ordering(pattern, perm);
  }
};

}  // namespace swarmbuild::tank
