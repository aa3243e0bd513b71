// Sets of small integer ids that share their storage: a set is a handle into
// one IdSets table, built as a fixed-depth binary trie over the ids (64 ids a
// leaf word) whose nodes are hash-consed. Equal sets have equal handles, and
// a set made from another by adding a few ids shares all but a path per id
// with it, so a long chain of sets each one id larger than the last costs
// O(length * log(universe)) storage, not O(length^2).
//
// Used where every node of a long derivation chain carries the set of names
// above it (the rule graph's tags, a shape's tags).
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

namespace proclod {

class IdSets {
public:
    using Set = std::uint32_t;  ///< a handle; 0 is the empty set
    static constexpr Set kEmpty = 0;

    /// A table for ids below `universe`.
    explicit IdSets(std::uint32_t universe);
    IdSets() : IdSets(64) {}

    Set insert(Set s, std::uint32_t id);
    Set unite(Set a, Set b);
    Set intersect(Set a, Set b);
    bool contains(Set s, std::uint32_t id) const;
    /// Whether every id of `ids` (any order) is in `s`.
    bool contains_all(Set s, std::span<const std::uint32_t> ids) const;
    /// The ids of `s`, sorted.
    std::vector<std::uint32_t> elements(Set s) const;
    std::size_t size(Set s) const;
    std::uint32_t universe() const { return universe_; }
    /// Trie nodes and leaf words stored (for tests of the sharing).
    std::size_t storage() const { return inner_.size() + words_.size(); }

private:
    std::uint32_t universe_;
    int levels_ = 0;                                  ///< inner levels above the leaf words
    std::vector<std::uint64_t> words_;                ///< level 0 handles; [0] = 0
    std::unordered_map<std::uint64_t, Set> word_ids_;
    std::vector<std::pair<Set, Set>> inner_;          ///< higher levels; [0] = empty
    std::unordered_map<std::uint64_t, Set> inner_ids_;

    Set word(std::uint64_t w);
    Set node(Set lo, Set hi);
    Set insert_at(Set s, std::uint32_t word_index, std::uint64_t bit, int level);
    Set unite_at(Set a, Set b, int level);
    Set intersect_at(Set a, Set b, int level);
    void collect(Set s, int level, std::uint32_t first_word, std::vector<std::uint32_t>& out) const;
};

}  // namespace proclod
