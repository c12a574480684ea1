#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tenon::csp {

// A set of values 0..size-1 of one variable, one bit each: domains and compatibility rows of the
// tree solver, where a whole domain is intersected with a row in a few machine words.
class Bitset {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  Bitset() = default;
  explicit Bitset(std::size_t size, bool filled = false)
      : words_((size + 63) / 64, filled ? ~std::uint64_t{0} : 0), size_(size) {
    if (filled) clear_tail();
  }

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool test(std::size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1U; }
  void set(std::size_t i) { words_[i >> 6] |= std::uint64_t{1} << (i & 63); }
  void reset(std::size_t i) { words_[i >> 6] &= ~(std::uint64_t{1} << (i & 63)); }

  [[nodiscard]] bool any() const {
    for (const std::uint64_t w : words_) {
      if (w != 0) return true;
    }
    return false;
  }
  [[nodiscard]] std::size_t count() const {
    std::size_t n = 0;
    for (const std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
    return n;
  }
  [[nodiscard]] bool intersects(const Bitset& other) const {
    for (std::size_t k = 0; k < words_.size(); ++k) {
      if ((words_[k] & other.words_[k]) != 0) return true;
    }
    return false;
  }
  // Keeps the values in both; returns whether any value is left.
  bool intersect(const Bitset& other) {
    std::uint64_t left = 0;
    for (std::size_t k = 0; k < words_.size(); ++k) left |= (words_[k] &= other.words_[k]);
    return left != 0;
  }
  void remove(const Bitset& other) {
    for (std::size_t k = 0; k < words_.size(); ++k) words_[k] &= ~other.words_[k];
  }
  void unite(const Bitset& other) {
    for (std::size_t k = 0; k < words_.size(); ++k) words_[k] |= other.words_[k];
  }

  // The first value at or after i, or npos.
  [[nodiscard]] std::size_t next(std::size_t i) const {
    if (i >= size_) return npos;
    std::size_t k = i >> 6;
    std::uint64_t w = words_[k] & (~std::uint64_t{0} << (i & 63));
    while (w == 0) {
      if (++k == words_.size()) return npos;
      w = words_[k];
    }
    return (k << 6) + static_cast<std::size_t>(std::countr_zero(w));
  }
  [[nodiscard]] std::size_t first() const { return next(0); }
  // The first value in both, or npos.
  [[nodiscard]] std::size_t first_common(const Bitset& other) const {
    for (std::size_t k = 0; k < words_.size(); ++k) {
      const std::uint64_t w = words_[k] & other.words_[k];
      if (w != 0) return (k << 6) + static_cast<std::size_t>(std::countr_zero(w));
    }
    return npos;
  }

  friend bool operator==(const Bitset&, const Bitset&) = default;

 private:
  void clear_tail() {
    if (size_ % 64 != 0) words_.back() &= (std::uint64_t{1} << (size_ % 64)) - 1;
  }

  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

}  // namespace tenon::csp
