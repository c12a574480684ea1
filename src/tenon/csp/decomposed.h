#pragma once

#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "tenon/core/random.h"
#include "tenon/csp/model.h"
#include "tenon/csp/search.h"

namespace tenon::csp {

// Block searches kept from one decomposed_search call to the next on the same model. Only blocks
// with no fixed neighbour are kept (their answer depends on nothing but their variables and label
// restrictions), so the cache is right for any spec. An answer cut short by a block budget is
// reused only under a budget no larger. Not thread-safe.
class DecomposedCache {
 public:
  struct Key {
    std::vector<VariableId> variables;
    std::vector<std::vector<std::int64_t>> labels;  // per variable; empty: unrestricted
    std::vector<SoftConstraintId> imposed;          // the imposed constraints inside the block
    auto operator<=>(const Key&) const = default;
  };
  struct Answer {
    SearchStatus status = SearchStatus::kStopped;  // kStopped: out of block budget
    std::uint64_t nodes = 0;                       // the budget it ran out of, when kStopped
    std::vector<ValueId> values;                   // parallel to the key's variables, when solved
  };

  [[nodiscard]] const Answer* find(const Key& key, std::optional<std::uint64_t> block_budget) const;
  void store(Key key, Answer answer);
  [[nodiscard]] std::size_t size() const { return answers_.size(); }
  [[nodiscard]] std::uint64_t hits() const { return hits_; }

 private:
  std::map<Key, Answer> answers_;
  mutable std::uint64_t hits_ = 0;
};

struct DecomposedOptions {
  // Each block search restarts with a new value order after this many nodes, the budget doubling
  // at every restart; 0: no restarts.
  std::uint64_t restart_nodes = 0;
  // Nodes one block search may use for one choice of its linking labels. A block that runs out
  // counts that choice as unsolved, and the result can no longer be a proof of infeasibility.
  // Empty: unlimited, and the search is complete.
  std::optional<std::uint64_t> block_node_budget;
  // Not owned; null: nothing kept between calls.
  DecomposedCache* cache = nullptr;
};

// Complete search by decomposition, for models whose free variables split into blocks that only
// imposed soft constraints join (in the grasp CSP: the operations, joined by transfers).
//
// Blocks are the connected components of the hard constraints among the free variables. The
// imposed label equalities group variables into classes that must share one label; a class with
// free members in two or more blocks links them. Fixing a linking class's label decouples its
// blocks, so the search eliminates blocks one at a time, like dynamic programming on a tree: a
// block with at most one open linking class is solved by backtracking once per label of that
// class (the labels it cannot take are removed from the class), and the labels left are what
// the rest of the model must agree on. When the operations form a tree, as an assembly's do,
// the blocks and classes form an acyclic hypergraph and no other search is needed; otherwise the
// label of one class is branched on. A block is solved afresh for every label, so the search
// costs the sum of the blocks' searches rather than their product.
//
// Same meaning of spec as backtracking (spec.label_restrictions must be empty); the node budget
// and the stop condition cover all the block searches. Returns kSolved, kInfeasible (proven
// unless a block ran out of its block_node_budget: then kStopped with kBudget) or kStopped.
SearchOutcome decomposed_search(const Model& model, const SearchSpec& spec, Rng& rng,
                                const DecomposedOptions& options = {});

}  // namespace tenon::csp
