// The renumberings bench_scaling measures (bench/disk_order.h): the Hilbert
// index is a curve (every cell once, each step to an edge neighbour), and a
// renumbered state holds the same disks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <tuple>
#include <vector>

#include "../../bench/disk_order.h"
#include "dem/dem.h"

namespace granudrag::bench {
namespace {

TEST(DiskOrder, HilbertIndexVisitsEveryCellOnceInEdgeSteps) {
  for (const int bits : {1, 2, 3, 5}) {
    const std::uint32_t side = 1u << bits;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> at(std::size_t{side} * side, {side, side});
    for (std::uint32_t x = 0; x < side; ++x)
      for (std::uint32_t y = 0; y < side; ++y) {
        const std::uint64_t d = hilbert_index(x, y, bits);
        ASSERT_LT(d, at.size()) << bits << " bits, cell " << x << ", " << y;
        EXPECT_EQ(at[d].first, side) << "index " << d << " given twice";
        at[d] = {x, y};
      }
    for (std::size_t d = 1; d < at.size(); ++d) {
      const int step =
          std::abs(static_cast<int>(at[d].first) - static_cast<int>(at[d - 1].first)) +
          std::abs(static_cast<int>(at[d].second) - static_cast<int>(at[d - 1].second));
      EXPECT_EQ(step, 1) << bits << " bits, from index " << d - 1 << " to " << d;
    }
    EXPECT_EQ(at.front(), std::make_pair(0u, 0u));  // starts in a corner
  }
}

TEST(DiskOrder, RenumberingKeepsTheDisksAndOnlyPermutesTheMobileOnes) {
  dem::Scene scene;
  scene.lx = 20.0;
  scene.ly = 11.0;
  scene.n_small = 90;
  scene.n_large = 60;
  scene.n_intruders = 0;
  dem::PackParams pp;
  pp.target_phi = 0.81;
  pp.phi_tolerance = 1e-2;
  const dem::State packed = dem::pack(scene, pp, 7).state;
  const auto mobile = static_cast<std::size_t>(packed.count(dem::Kind::Mobile));
  auto disks = [&](const dem::State& s) {
    std::vector<std::tuple<double, double, double, double, std::int32_t>> v;
    for (std::size_t i = 0; i < mobile; ++i)
      v.emplace_back(s.x[i], s.y[i], s.radius[i], s.mass[i], s.species[i]);
    std::sort(v.begin(), v.end());
    return v;
  };
  for (const char* order : {"hilbert", "random"}) {
    const dem::State s = reorder_mobile_disks(packed, order);
    EXPECT_EQ(disks(s), disks(packed)) << order;
    EXPECT_NE(s.x, packed.x) << order << " left the ids as they were";
    // Walls and intruders keep their ids.
    for (std::size_t i = mobile; i < packed.size(); ++i) {
      EXPECT_EQ(s.x[i], packed.x[i]) << order;
      EXPECT_EQ(s.kind[i], packed.kind[i]) << order;
    }
  }
  EXPECT_EQ(reorder_mobile_disks(packed, "rows"), packed);
  EXPECT_THROW(reorder_mobile_disks(packed, "spiral"), std::invalid_argument);
}

}  // namespace
}  // namespace granudrag::bench
