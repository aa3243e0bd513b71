// Shared id sets (core/id_sets.hpp): the operations agree with std::set, equal
// sets have equal handles, and a chain of growing sets shares its storage.
#include "core/id_sets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

using namespace proclod;

TEST(IdSets, AgreesWithStdSet) {
    std::mt19937 rng(7);
    IdSets t(1000);
    for (int round = 0; round < 200; ++round) {
        std::set<std::uint32_t> a, b;
        IdSets::Set ha = IdSets::kEmpty, hb = IdSets::kEmpty;
        for (int k = 0; k < 40; ++k) {
            const std::uint32_t x = rng() % 1000, y = rng() % 1000;
            a.insert(x);
            b.insert(y);
            ha = t.insert(ha, x);
            hb = t.insert(hb, y);
        }
        EXPECT_EQ(t.elements(ha), std::vector<std::uint32_t>(a.begin(), a.end()));
        std::vector<std::uint32_t> u, i;
        std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(u));
        std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(i));
        EXPECT_EQ(t.elements(t.unite(ha, hb)), u);
        EXPECT_EQ(t.elements(t.intersect(ha, hb)), i);
        for (std::uint32_t x = 0; x < 1000; x += 37) EXPECT_EQ(t.contains(ha, x), a.count(x) > 0);
        // Equal sets, equal handles, however they were built.
        IdSets::Set again = IdSets::kEmpty;
        for (auto it = a.rbegin(); it != a.rend(); ++it) again = t.insert(again, *it);
        EXPECT_EQ(again, ha);
    }
    EXPECT_EQ(t.insert(IdSets::kEmpty, 5000), IdSets::kEmpty);  // outside the universe
}

TEST(IdSets, AChainOfGrowingSetsSharesItsStorage) {
    constexpr std::uint32_t n = 20000;
    IdSets t(n);
    IdSets::Set s = IdSets::kEmpty;
    for (std::uint32_t i = 0; i < n; ++i) s = t.insert(s, i);
    EXPECT_EQ(t.size(s), std::size_t(n));
    // About one trie path per set, not one element per member of every set.
    EXPECT_LT(t.storage(), std::size_t(n) * 16);
}
