#pragma once

#include <cstddef>
#include <vector>

namespace tenon::planners {

// Walks the k-subsets of {0, ..., n-1} in lexicographic order without materializing them: the
// planners' combination spaces can be far too large to list.
class SubsetCursor {
 public:
  SubsetCursor(std::size_t n, std::size_t k);
  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] const std::vector<std::size_t>& subset() const { return indices_; }
  void advance();

 private:
  std::size_t n_;
  std::vector<std::size_t> indices_;
  bool valid_;
};

// Walks every choice of one index per position, where position i has radices[i] choices
// (mixed-radix counting, last position fastest).
class ProductCursor {
 public:
  explicit ProductCursor(std::vector<std::size_t> radices);
  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] const std::vector<std::size_t>& digits() const { return digits_; }
  void advance();

 private:
  std::vector<std::size_t> radices_;
  std::vector<std::size_t> digits_;
  bool valid_;
};

}  // namespace tenon::planners
