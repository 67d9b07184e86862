// Small helpers the benchmark programs share.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace betty::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

// The scenarios of problems/betty under `source` that have a world file beside them, by name.
struct Shipped {
  std::string name, problem, world;
};
inline std::vector<Shipped> shipped_scenarios(const std::string& source) {
  namespace fs = std::filesystem;
  std::vector<fs::path> problems;
  for (const auto& f : fs::directory_iterator(source + "/problems/betty"))
    if (f.path().extension() == ".pddl") problems.push_back(f.path());
  std::sort(problems.begin(), problems.end());
  std::vector<Shipped> out;
  for (const fs::path& p : problems) {
    fs::path w = p;
    w.replace_extension(".yaml");
    if (fs::exists(w)) out.push_back({p.stem().string(), p.string(), w.string()});
  }
  return out;
}

}  // namespace betty::bench
