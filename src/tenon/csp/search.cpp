#include "tenon/csp/search.h"

#include <algorithm>
#include <iterator>
#include <sstream>

#include "tenon/core/error.h"
#include "tenon/csp/search_problem.h"

namespace tenon::csp {

std::string_view to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::kSolved:
      return "solved";
    case SearchStatus::kInfeasible:
      return "infeasible";
    case SearchStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

namespace detail {

std::vector<std::int64_t> common_labels(std::span<const std::int64_t> a,
                                        std::span<const std::int64_t> b) {
  std::vector<std::int64_t> both;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  return both;
}

FreeGroups group_free(const SearchProblem& problem, const std::function<bool(const Arc&)>& joins) {
  const std::size_t n = problem.is_free.size();
  UnionFind roots(n);
  for (VariableId x : problem.free) {
    for (const Arc& arc : problem.arcs[x.index()]) {
      if (joins(arc) && problem.is_free[arc.other.index()] != 0)
        roots.join(x.index(), arc.other.index());
    }
  }
  FreeGroups groups;
  groups.group_of.assign(n, FreeGroups::kNone);
  std::vector<std::size_t> group_of_root(n, FreeGroups::kNone);
  std::vector<VariableId> sorted = problem.free;
  std::sort(sorted.begin(), sorted.end());
  for (VariableId x : sorted) {
    std::size_t& g = group_of_root[roots.root(x.index())];
    if (g == FreeGroups::kNone) {
      g = groups.members.size();
      groups.members.emplace_back();
    }
    groups.members[g].push_back(x);
    groups.group_of[x.index()] = g;
  }
  return groups;
}

LabelClasses label_classes(const SearchProblem& problem) {
  const Model& model = *problem.model;
  LabelClasses result;
  result.classes = group_free(problem, [](const Arc& arc) { return arc.soft.valid(); });
  const auto& members = result.classes.members;
  result.labels.resize(members.size());
  result.pinned.assign(members.size(), 0);
  for (std::size_t c = 0; c < members.size(); ++c) {
    auto& labels = result.labels[c];
    for (VariableId x : members[c]) {
      std::vector<std::int64_t> own;
      if (problem.restricted[x.index()] != 0) {
        for (ValueId v : problem.allowed[x.index()]) own.push_back(model.label(x, v));
        std::sort(own.begin(), own.end());
        own.erase(std::unique(own.begin(), own.end()), own.end());
      } else {
        const auto all = model.distinct_labels(x);
        own.assign(all.begin(), all.end());
      }
      labels = x == members[c].front() ? std::move(own) : common_labels(labels, own);
      for (const Arc& arc : problem.arcs[x.index()]) {
        if (!arc.soft.valid() || problem.is_free[arc.other.index()] != 0) continue;
        const std::int64_t fixed = model.label(arc.other, problem.given.value(arc.other));
        labels = common_labels(labels, std::span<const std::int64_t>(&fixed, 1));
        result.pinned[c] = 1;
      }
    }
  }
  return result;
}

namespace {

template <typename... Parts>
[[noreturn]] void misuse(const Parts&... parts) {
  std::ostringstream message;
  (message << ... << parts);
  throw Error(message.str());
}

// The free variables, each once and in the model, with the scores kScored needs.
void add_free(SearchProblem& problem, const Model& model, const SearchSpec& spec) {
  const std::size_t n = model.num_variables();
  problem.is_free.assign(n, 0);
  for (VariableId x : spec.free) {
    if (!x.valid() || x.index() >= n) {
      misuse("search: expected free variables in [0, ", n, "); got ", x);
    }
    if (problem.is_free[x.index()] != 0) {
      misuse("search: expected each free variable once; got ", x, " twice");
    }
    problem.is_free[x.index()] = 1;
    problem.free.push_back(x);
    if (spec.value_order == ValueOrder::kScored &&
        (spec.value_scores == nullptr || spec.value_scores->size() <= x.index() ||
         (*spec.value_scores)[x.index()].size() != model.domain_size(x))) {
      misuse("search: ValueOrder::kScored needs one score per value of free variable ", x);
    }
  }
}

void add_imposed(SearchProblem& problem, const Model& model, const SearchSpec& spec) {
  std::vector<char> seen_imposed(model.num_soft_constraints(), 0);
  for (SoftConstraintId c : spec.imposed) {
    if (!c.valid() || c.index() >= model.num_soft_constraints()) {
      misuse("search: expected imposed soft constraints in [0, ", model.num_soft_constraints(),
             "); got ", c);
    }
    // Imposing a constraint twice means the same as once; keep it once so counts stay honest.
    if (seen_imposed[c.index()] != 0) continue;
    seen_imposed[c.index()] = 1;
    problem.imposed.push_back(c);
  }
}

// Label restrictions on free variables, at most one each, their labels sorted without repeats.
void add_label_restrictions(SearchProblem& problem, const Model& model, const SearchSpec& spec) {
  const std::size_t n = model.num_variables();
  problem.allowed.resize(n);
  problem.restricted.assign(n, 0);
  for (const LabelRestriction& restriction : spec.label_restrictions) {
    const VariableId x = restriction.variable;
    if (!x.valid() || x.index() >= n || problem.is_free[x.index()] == 0) {
      misuse("search: expected label restrictions on free variables only; got ", x);
    }
    if (problem.restricted[x.index()] != 0) {
      misuse("search: expected at most one label restriction per variable; got two for ", x);
    }
    if (!std::is_sorted(restriction.labels.begin(), restriction.labels.end()) ||
        std::adjacent_find(restriction.labels.begin(), restriction.labels.end()) !=
            restriction.labels.end()) {
      misuse("search: expected the restricted labels of ", x, " sorted, without repeats");
    }
    problem.restricted[x.index()] = 1;
    auto& allowed = problem.allowed[x.index()];
    for (std::int64_t label : restriction.labels) {
      const auto values = model.values_with_label(x, label);
      allowed.insert(allowed.end(), values.begin(), values.end());
    }
  }
}

// Per free variable, the hard constraints to present neighbours, then the imposed soft ones.
void add_arcs(SearchProblem& problem, const Model& model) {
  problem.arcs.resize(model.num_variables());
  for (VariableId x : problem.free) {
    for (const Neighbour& neighbour : model.neighbours(x)) {
      if (problem.present(neighbour.variable)) {
        problem.arcs[x.index()].push_back({neighbour.variable, neighbour.constraint, {}});
      }
    }
  }
  for (SoftConstraintId c : problem.imposed) {
    const SoftConstraint& constraint = model.soft_constraint(c);
    if (!problem.present(constraint.first) || !problem.present(constraint.second)) continue;
    if (problem.is_free[constraint.first.index()] != 0) {
      problem.arcs[constraint.first.index()].push_back({constraint.second, {}, c});
    }
    if (problem.is_free[constraint.second.index()] != 0) {
      problem.arcs[constraint.second.index()].push_back({constraint.first, {}, c});
    }
  }
}

}  // namespace

SearchProblem make_search_problem(const Model& model, const SearchSpec& spec) {
  SearchProblem problem;
  problem.model = &model;
  problem.given = spec.given.size() == 0 ? Assignment(model.num_variables()) : spec.given;
  check_fits(model, problem.given);
  add_free(problem, model, spec);
  add_imposed(problem, model, spec);
  add_label_restrictions(problem, model, spec);
  add_arcs(problem, model);
  return problem;
}

bool fixed_part_consistent(const SearchProblem& problem, SearchStats& stats) {
  const Model& model = *problem.model;
  const auto fixed_and_given = [&](VariableId x) {
    return problem.is_free[x.index()] == 0 && problem.given.assigned(x);
  };
  for (SoftConstraintId c : problem.imposed) {
    const SoftConstraint& constraint = model.soft_constraint(c);
    if (fixed_and_given(constraint.first) && fixed_and_given(constraint.second) &&
        !soft_satisfied(model, problem.given, c)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < model.num_hard_constraints(); ++i) {
    const HardConstraintId c(i);
    const HardConstraint& constraint = model.hard_constraint(c);
    if (!fixed_and_given(constraint.first) || !fixed_and_given(constraint.second)) continue;
    ++stats.oracle_checks;
    if (!model.consistent(c, constraint.first, problem.given.value(constraint.first),
                          problem.given.value(constraint.second))) {
      return false;
    }
  }
  return true;
}

SearchOutcome make_outcome(SearchStatus status, StopReason reason, Assignment assignment,
                           const SearchStats& stats) {
  SearchOutcome outcome;
  outcome.status = status;
  outcome.stop_reason = status == SearchStatus::kStopped ? reason : StopReason::kCompleted;
  outcome.assignment = std::move(assignment);
  outcome.stats = stats;
  return outcome;
}

}  // namespace detail
}  // namespace tenon::csp
