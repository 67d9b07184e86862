// Landmarks and the landmark-count heuristic (in the spirit of LAMA's).
//
// Landmarks: facts that every plan makes true at some point. They are computed once, from the
// initial state, by label propagation over the delete relaxation (planner/heuristics/relaxation.h):
//
//   LM(p) = {p}                                    for facts of the initial state
//   LM(p) = {p} ∪ ⋂ over achievers a of p of ⋃ over preconditions q of a of LM(q)   otherwise
//
// iterated to the fixpoint (the sets only shrink once assigned). The fact landmarks are LM(goal);
// for a landmark p, the other landmarks in LM(p) must be true before p (natural orderings). Then
// disjunctive landmarks (add_disjunctive_landmarks below): sets of facts one of which every plan
// makes true. A disjunctive landmark holds in a state when one of its facts does.
//
// Counting is path-dependent: along the path to a state the search reports each transition, and a
// landmark is *accepted* in a state when it was accepted in the parent, or it holds now and all its
// ordered predecessors were accepted in the parent. When a state is reached again on another path,
// its accepted set is the intersection. The value is
//
//   h(s) = cost(landmarks not accepted in s) + cost(landmarks required again in s)
//
// where a landmark is required again when it is accepted, false in s, and a goal (with lmcount-gn
// also when every possible first achiever of a landmark not accepted yet requires it: a
// greedy-necessary ordering, as LAMA's), and a
// landmark costs what its cheapest achiever costs in the search's cost type (as LAMA's landmark
// heuristic; with `one`, the default of the greedy searches, each counts 1). Not admissible. A
// landmark that is not accepted and not relaxed-reachable from s would prove a dead end; that
// test is left to the other heuristics of the search.
//
// Preferred operators (as LAMA's): the achievers of the landmarks due next (not accepted, their
// predecessors accepted) and of the landmarks required again; the search keeps the applicable ones.
//
// Orderings: the natural ones of the labels, and reasonable ones from the task's mutex groups
// (planner/invariants.h): see add_reasonable_orderings in landmarks.cc.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "planner/heuristics/heuristic.h"

namespace betty::planner {

// What the landmarks and their counting include. LandmarkOptions::named gives each heuristic
// name's: `lmcount` all but greedy_necessary_again; `lmcount-gn` all; `lmcount-natural` the fact
// landmarks with their natural orderings only (betty's landmarks until 2026-12-20).
struct LandmarkOptions {
  bool complements = true;  // landmarks "not f" (facts that conditions require false)
  bool disjunctive = true;  // disjunctive landmarks
  bool reasonable = true;   // reasonable orderings from the mutex groups
  // Required again also when a landmark not accepted yet needs it greedy-necessarily (not only
  // when it is a goal).
  bool greedy_necessary_again = false;
  static LandmarkOptions named(const std::string& name);
};

class LandmarkCountHeuristic : public Heuristic {
 public:
  // `cost_type`: how landmarks cost (each its cheapest achiever's cost). `name`: lmcount,
  // lmcount-gn or lmcount-natural (LandmarkOptions).
  LandmarkCountHeuristic(const Task& task, CostType cost_type, const std::string& name = "lmcount");

  void notify_initial(uint32_t id, const uint64_t* bits) override;
  void notify_transition(uint32_t parent, uint32_t child, const uint64_t* child_bits,
                         bool first_time) override;

  size_t num_landmarks() const { return landmarks_.size(); }
  size_t num_reasonable_orderings() const { return reasonable_orderings_; }
  size_t num_disjunctive() const { return num_disjunctive_; }
  // The landmarks, as propositions of the relaxation with complements (planner/heuristics/
  // relaxation.h: a fact id, or a complement "not f"): the single ones first, then the
  // disjunctive ones. landmarks()[i] is the proposition of a single landmark and the first one of
  // a disjunctive one; members(i) has all; name() says them as PDDL. predecessors() gives each
  // landmark's ordered predecessors (indices).
  const std::vector<FactId>& landmarks() const { return landmarks_; }
  const std::vector<FactId>& members(size_t i) const { return members_[i]; }
  std::string name(const Task& task, size_t i) const;  // "(on a b)", "(not (clear c))", "(or ...)"
  // Per landmark: the landmarks that every possible first achiever of it requires (indices).
  std::vector<uint32_t> greedy_necessary_predecessors(size_t i) const;
  const std::vector<std::vector<uint32_t>>& predecessors() const { return preds_; }

 protected:
  // With what was noted for `state` (along the paths to it): the count above. Without (kNoState,
  // or a state never reported): the landmarks that do not hold in it.
  int64_t compute(uint32_t state, const uint64_t* bits, const EvaluationRequest& ask,
                  Evaluation& out) override;

 private:
  uint64_t* accepted(uint32_t id);
  bool holds(size_t i, const uint64_t* bits) const;  // one of its facts holds in `bits`
  // Disjunctive landmarks (as LAMA's): when every possible first achiever of a landmark (see
  // FirstAchievers in landmarks.cc) requires a fact of
  // predicate P, one of those facts holds before it is reached; a set of at most four facts, none
  // of them true initially, a fact landmark or in another disjunctive landmark, is a landmark
  // ordered before it (greedy-necessarily). Found from each landmark in turn, the new ones
  // included. `index` maps a fact to its fact landmark (-1: none); `label` holds the facts' labels,
  // `w` words each.
  // `first` holds each landmark's possible first achievers and gets the new ones', which
  // `first_of` computes. A new disjunctive landmark's greedy-necessary predecessors are the fact
  // landmarks that all its possible first achievers require (`complement`: the complement
  // proposition of each fact, or -1).
  using FirstOf = std::function<std::vector<uint32_t>(size_t landmark)>;
  void add_disjunctive_landmarks(const Task& task, const std::vector<int64_t>& complement,
                                 const std::vector<uint64_t>& init,
                                 const std::vector<int32_t>& index,
                                 const std::vector<uint64_t>& label, size_t w,
                                 std::vector<std::vector<uint32_t>>& first,
                                 const FirstOf& first_of);
  void add_achievers(size_t landmark, std::vector<uint32_t>& out) const {
    out.insert(out.end(), achievers_[landmark].begin(), achievers_[landmark].end());
  }

  LandmarkOptions options_;
  std::vector<FactId> landmarks_;
  std::vector<std::vector<FactId>> members_;  // per landmark: its propositions
  size_t num_facts_ = 0;                      // propositions below it are facts
  FactId first_complement_ = 0;               // complement_of_[p - first_complement_] is false
  std::vector<FactId> complement_of_;         // when proposition p holds
  size_t num_disjunctive_ = 0;
  std::vector<std::vector<uint32_t>> preds_;
  std::vector<char> is_goal_;                     // per landmark
  std::vector<std::vector<uint32_t>> achievers_;  // per landmark: the operators that add it
  // per landmark: the landmarks whose every possible first achiever requires it
  // (greedy-necessary orderings)
  std::vector<std::vector<uint32_t>> gn_successors_;
  std::vector<int64_t> cost_;  // per landmark: its cheapest achiever's cost
  bool unit_ = true;           // every landmark costs 1
  size_t reasonable_orderings_ = 0;
  size_t words_ = 0;                // of an accepted set
  std::vector<uint64_t> accepted_;  // per state, words_ each
  std::vector<char> known_;         // per state: accepted set assigned
  std::vector<uint64_t> scratch_;
};

}  // namespace betty::planner
