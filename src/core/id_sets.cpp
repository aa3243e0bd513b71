// Hash-consed tries of id sets (id_sets.hpp). Recursion goes one call per
// trie level, at most 27 for 32-bit ids, whatever the sets hold.
#include "core/id_sets.hpp"

#include <bit>

namespace proclod {

IdSets::IdSets(std::uint32_t universe) : universe_(universe) {
    const std::uint64_t words = (std::uint64_t(universe) + 63) / 64;
    while ((std::uint64_t(1) << levels_) < words) ++levels_;
    words_.push_back(0);
    inner_.emplace_back(kEmpty, kEmpty);
}

IdSets::Set IdSets::word(std::uint64_t w) {
    if (w == 0) return kEmpty;
    auto [it, fresh] = word_ids_.emplace(w, Set(words_.size()));
    if (fresh) words_.push_back(w);
    return it->second;
}

IdSets::Set IdSets::node(Set lo, Set hi) {
    if (lo == kEmpty && hi == kEmpty) return kEmpty;
    const std::uint64_t key = (std::uint64_t(lo) << 32) | hi;
    auto [it, fresh] = inner_ids_.emplace(key, Set(inner_.size()));
    if (fresh) inner_.emplace_back(lo, hi);
    return it->second;
}

IdSets::Set IdSets::insert_at(Set s, std::uint32_t word_index, std::uint64_t bit, int level) {
    if (level == 0) return word(words_[s] | bit);
    const bool high = (word_index >> (level - 1)) & 1u;
    auto [lo, hi] = inner_[s];
    if (high) hi = insert_at(hi, word_index, bit, level - 1);
    else lo = insert_at(lo, word_index, bit, level - 1);
    return node(lo, hi);
}

IdSets::Set IdSets::insert(Set s, std::uint32_t id) {
    if (id >= universe_ || contains(s, id)) return s;
    return insert_at(s, id / 64, std::uint64_t(1) << (id % 64), levels_);
}

IdSets::Set IdSets::unite_at(Set a, Set b, int level) {
    if (a == b || b == kEmpty) return a;
    if (a == kEmpty) return b;
    if (level == 0) return word(words_[a] | words_[b]);
    const auto [alo, ahi] = inner_[a];
    const auto [blo, bhi] = inner_[b];
    const Set lo = unite_at(alo, blo, level - 1);
    const Set hi = unite_at(ahi, bhi, level - 1);
    return node(lo, hi);
}

IdSets::Set IdSets::unite(Set a, Set b) { return unite_at(a, b, levels_); }

IdSets::Set IdSets::intersect_at(Set a, Set b, int level) {
    if (a == b) return a;
    if (a == kEmpty || b == kEmpty) return kEmpty;
    if (level == 0) return word(words_[a] & words_[b]);
    const auto [alo, ahi] = inner_[a];
    const auto [blo, bhi] = inner_[b];
    const Set lo = intersect_at(alo, blo, level - 1);
    const Set hi = intersect_at(ahi, bhi, level - 1);
    return node(lo, hi);
}

IdSets::Set IdSets::intersect(Set a, Set b) { return intersect_at(a, b, levels_); }

bool IdSets::contains(Set s, std::uint32_t id) const {
    if (id >= universe_) return false;
    const std::uint32_t w = id / 64;
    for (int level = levels_; level > 0 && s != kEmpty; --level)
        s = ((w >> (level - 1)) & 1u) ? inner_[s].second : inner_[s].first;
    return s != kEmpty && ((words_[s] >> (id % 64)) & 1u);
}

bool IdSets::contains_all(Set s, std::span<const std::uint32_t> ids) const {
    for (std::uint32_t id : ids)
        if (!contains(s, id)) return false;
    return true;
}

void IdSets::collect(Set s, int level, std::uint32_t first_word, std::vector<std::uint32_t>& out) const {
    if (s == kEmpty) return;
    if (level == 0) {
        for (std::uint64_t w = words_[s]; w; w &= w - 1)
            out.push_back(first_word * 64 + std::uint32_t(std::countr_zero(w)));
        return;
    }
    collect(inner_[s].first, level - 1, first_word, out);
    collect(inner_[s].second, level - 1, first_word + (std::uint32_t(1) << (level - 1)), out);
}

std::vector<std::uint32_t> IdSets::elements(Set s) const {
    std::vector<std::uint32_t> out;
    collect(s, levels_, 0, out);
    return out;
}

std::size_t IdSets::size(Set s) const { return elements(s).size(); }

}  // namespace proclod
