// Blind and goal-count heuristics, and the factory of all heuristics.
#include <algorithm>

#include "planner/heuristics/heuristic.h"
#include "planner/heuristics/landmarks.h"
#include "planner/heuristics/lmcut.h"
#include "planner/heuristics/relaxation.h"
#include "planner/state.h"

namespace betty::planner {

namespace {

class BlindHeuristic : public Heuristic {
 public:
  BlindHeuristic(const Task& task, CostType cost_type) : Heuristic("blind"), task_(task) {
    for (const Operator& op : task.operators)
      min_cost_ = std::min(min_cost_, adjusted_cost(op.cost, cost_type));
    if (task.operators.empty()) min_cost_ = 0;
  }
  int64_t compute(uint32_t, const uint64_t* bits, const EvaluationRequest&, Evaluation&) override {
    return goal_holds(task_, bits) ? 0 : min_cost_;
  }

 private:
  const Task& task_;
  int64_t min_cost_ = kDeadEnd;
};

class GoalCountHeuristic : public Heuristic {
 public:
  explicit GoalCountHeuristic(const Task& task) : Heuristic("goalcount"), task_(task) {}
  int64_t compute(uint32_t, const uint64_t* bits, const EvaluationRequest&, Evaluation&) override {
    int64_t h = 0;
    for (FactId f : task_.goal_pos) h += test_bit(bits, f) ? 0 : 1;
    for (FactId f : task_.goal_neg) h += test_bit(bits, f) ? 1 : 0;
    return h;
  }

 private:
  const Task& task_;
};

}  // namespace

const std::vector<HeuristicInfo>& heuristics() {
  // name, admissible, path-dependent, preferred operators, successor bounds, at most h+
  static const std::vector<HeuristicInfo> all = {
      {"blind", true, false, false, false, false},
      {"goalcount", false, false, false, false, false},
      {"hmax", true, false, false, false, true},
      {"hadd", false, false, false, false, false},
      {"ff", false, false, true, false, false},
      {"lmcut", true, false, false, true, true},
      {"lmcut-alt", true, false, false, true, true},
      {"lmcount", false, true, true, false, false},
      {"lmcount-gn", false, true, true, false, false},
      {"lmcount-natural", false, true, true, false, false}};
  return all;
}

const HeuristicInfo* heuristic_info(const std::string& name) {
  for (const HeuristicInfo& h : heuristics())
    if (name == h.name) return &h;
  return nullptr;
}

std::string heuristic_names(bool admissible_only) {
  std::string out;
  for (const HeuristicInfo& h : heuristics())
    if (h.admissible || !admissible_only) out += (out.empty() ? "" : ", ") + std::string(h.name);
  return out;
}

std::unique_ptr<Heuristic> make_heuristic(const std::string& name, const Task& task,
                                          CostType cost_type) {
  if (name == "blind") return std::make_unique<BlindHeuristic>(task, cost_type);
  if (name == "goalcount") return std::make_unique<GoalCountHeuristic>(task);
  if (name == "hmax")
    return std::make_unique<RelaxationHeuristic>(task, cost_type, RelaxationHeuristic::Kind::kMax);
  if (name == "hadd")
    return std::make_unique<RelaxationHeuristic>(task, cost_type, RelaxationHeuristic::Kind::kAdd);
  if (name == "ff")
    return std::make_unique<RelaxationHeuristic>(task, cost_type, RelaxationHeuristic::Kind::kFF);
  if (name == "lmcut") return std::make_unique<LmCutHeuristic>(task, cost_type);
  if (name == "lmcut-alt")
    return std::make_unique<LmCutHeuristic>(task, cost_type, LmCutTies::kFirstQueued);
  if (name == "lmcount" || name == "lmcount-gn" || name == "lmcount-natural")
    return std::make_unique<LandmarkCountHeuristic>(task, cost_type, name);
  return nullptr;
}

}  // namespace betty::planner
