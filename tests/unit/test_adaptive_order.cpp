// The chunk order of adaptive light sampling (lights/chunk_order.h): a permutation whose every prefix of 2^j
// chunks is spread over the light like a Sobol net (docs/SAMPLING.md "Adaptive sampling").
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "lights/chunk_order.h"

namespace phongcl {

// An 8 x 8 grid of chunk centroids on a light in the x-z plane (y has no extent): each prefix of 4^j chunks has
// exactly one chunk in each of the 4^j squares of side 8 / 2^j chunks (the (0,2)-net property of dimensions 1-2,
// met cell for cell because the Sobol points are shifted off the cell borders), and the order is a permutation.
TEST(AdaptiveOrder, PrefixesOfAGridAreNets) {
  std::vector<glm::dvec3> c;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) c.emplace_back((i + 0.5) / 8.0, 2.0, (j + 0.5) / 8.0);
  const auto order = spread_chunk_order(c, glm::dvec3(0, 2, 0), glm::dvec3(1, 2, 1));
  ASSERT_EQ(order.size(), 64u);
  EXPECT_EQ(std::set<std::uint32_t>(order.begin(), order.end()).size(), 64u);
  for (int level : {1, 2, 4, 8}) {  // squares per side; prefix of level^2 chunks
    const int side = 8 / level;
    std::set<int> squares;
    for (int k = 0; k < level * level; ++k) {
      const int i = static_cast<int>(order[k]) % 8, j = static_cast<int>(order[k]) / 8;
      squares.insert((j / side) * level + i / side);
    }
    EXPECT_EQ(squares.size(), static_cast<std::size_t>(level * level)) << "prefix of " << level * level;
  }
  // The first 2 chunks lie in the two halves of x (the first axis of the equal extents: dimension 1).
  std::set<int> halves;
  for (int k = 0; k < 2; ++k) halves.insert(static_cast<int>(order[k]) % 8 / 4);
  EXPECT_EQ(halves.size(), 2u);
}

TEST(AdaptiveOrder, SmallAndHugeLightsKeepTheirOrder) {
  const std::vector<glm::dvec3> two = {glm::dvec3(0), glm::dvec3(1)};
  EXPECT_EQ(spread_chunk_order(two, glm::dvec3(0), glm::dvec3(1)), (std::vector<std::uint32_t>{0, 1}));
  std::vector<glm::dvec3> many(4097, glm::dvec3(0.5));
  const auto order = spread_chunk_order(many, glm::dvec3(0), glm::dvec3(1));
  for (std::uint32_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], i);
  // No extent at all (every sample at one point): nothing to spread over.
  std::vector<glm::dvec3> same(10, glm::dvec3(0.25));
  const auto o = spread_chunk_order(same, glm::dvec3(0.25), glm::dvec3(0.25));
  for (std::uint32_t i = 0; i < o.size(); ++i) EXPECT_EQ(o[i], i);
}

}  // namespace phongcl
