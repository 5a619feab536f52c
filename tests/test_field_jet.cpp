#include <gtest/gtest.h>

#include <set>

#include "ridges/field/field_jet.hpp"

namespace ridges {

TEST(FieldJet, IndexIsABijectionOrderedByTotalOrder) {
  std::set<int> seen;
  int previous_order_end = 0;
  for (int n = 0; n <= 4; ++n) {
    int lo = kJetSize, hi = -1;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; a + b <= n; ++b) {
        const int i = jet_index(a, b, n - a - b);
        EXPECT_TRUE(seen.insert(i).second) << a << b << n - a - b;
        lo = std::min(lo, i);
        hi = std::max(hi, i);
      }
    EXPECT_EQ(lo, previous_order_end);
    previous_order_end = hi + 1;
  }
  EXPECT_EQ(static_cast<int>(seen.size()), kJetSize);
  EXPECT_EQ(*seen.rbegin(), kJetSize - 1);
  EXPECT_EQ(jet_index(1, 0, 0), 1);
  EXPECT_EQ(jet_index(0, 1, 0), 2);
  EXPECT_EQ(jet_index(0, 0, 1), 3);
}

}  // namespace ridges
