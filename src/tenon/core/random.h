#pragma once

#include <cstdint>
#include <vector>

namespace tenon {

// A small, fast, deterministic generator (xoshiro256**, seeded through SplitMix64). Every random
// choice in tenon draws from an Rng passed in explicitly: there is no global generator, and the
// same seed gives the same stream on every platform (unlike std:: distributions, whose output is
// implementation-defined).
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t next();
  // Uniform in [0, 1).
  double uniform();
  // Uniform in [low, high).
  double uniform(double low, double high);
  // Uniform integer in [0, bound); bound must be positive.
  std::uint64_t below(std::uint64_t bound);
  // Uniform integer index into a container of the given size (size > 0).
  std::size_t index(std::size_t size) { return static_cast<std::size_t>(below(size)); }
  // A child generator whose stream does not overlap this one in practice.
  Rng split();

  template <typename T>
  void shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i) {
      std::size_t j = index(i);
      std::swap(items[i - 1], items[j]);
    }
  }

 private:
  std::uint64_t state_[4];
};

}  // namespace tenon
