#include "tenon/planners/combinations.h"

namespace tenon::planners {

SubsetCursor::SubsetCursor(std::size_t n, std::size_t k) : n_(n), indices_(k), valid_(k <= n) {
  for (std::size_t i = 0; i < k; ++i) indices_[i] = i;
}

void SubsetCursor::advance() {
  const std::size_t k = indices_.size();
  if (!valid_) return;
  std::size_t i = k;
  while (i > 0 && indices_[i - 1] == n_ - k + (i - 1)) --i;
  if (i == 0) {
    valid_ = false;
    return;
  }
  ++indices_[i - 1];
  for (std::size_t j = i; j < k; ++j) indices_[j] = indices_[j - 1] + 1;
}

ProductCursor::ProductCursor(std::vector<std::size_t> radices)
    : radices_(std::move(radices)), digits_(radices_.size(), 0), valid_(true) {
  for (std::size_t r : radices_) {
    if (r == 0) valid_ = false;
  }
}

void ProductCursor::advance() {
  if (!valid_) return;
  for (std::size_t i = digits_.size(); i > 0; --i) {
    if (++digits_[i - 1] < radices_[i - 1]) return;
    digits_[i - 1] = 0;
  }
  valid_ = false;
}

}  // namespace tenon::planners
