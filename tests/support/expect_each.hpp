#pragma once
// Two sequences compared element by element: the same length, then the same fields in each pair,
// each failure traced to its index.
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace swarmbuild::support {

/// Expects `got` to be as long as `expected` (a fatal failure of this call if not) and, for every
/// index i, `fields(got[i]) == fields(expected[i])`; `fields` picks what must agree, e.g.
/// `[](const auto& p) { return std::tie(p.cell, p.t); }`.
template <class T, class Fields>
void expectEach(const std::vector<T>& got, const std::vector<T>& expected, Fields fields) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(fields(got[i]), fields(expected[i])) << "element " << i;
  }
}

}  // namespace swarmbuild::support
