// gridworld: a non-geometric example plugin. The world is a map of cells read from a text file
// (option `map`, or `world` as `betty plan --world FILE` passes it):
//
//     #########      '#' wall, '.' floor,
//     #A..1..B#      'A'..'Z' places: PDDL objects a..z (type place),
//     #.#####.#      '1'..'9' doors:  PDDL objects door1..door9 (type door), closed at the start
//     #...C...#
//     #########
//
// A world state is which doors are open: one byte '0' or '1' per door, in digit order.
//   predicate (reachable ?from ?to - place)    a path of floor cells, places and open doors
//   predicate (door-reachable ?p - place ?d - door)
//                                               a cell next to door d is reachable from p
//   effect    (walk ?from ?to - place)         world unchanged; cost = length of a shortest path
//   effect    (open-door ?p - place ?d - door) door d opens; cost = 2 * steps from p to the cell
//                                               next to it (there and back)
// Every answer is a breadth-first search on the map, so the plugin is deterministic and betty
// caches it. Options: map=FILE (or world=FILE), and forbid=X-Y: the transition check rejects every
// walk from place X to place Y (to exercise betty's refinement loop). Having rejected such a walk
// once, the plugin knows it rejects it whatever the doors (known_rejection), so betty's next
// searches leave out every walk X to Y, not only the one in the world it was rejected in.
#include <algorithm>
#include <array>
#include <betty/plugin.hpp>
#include <cctype>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <string>
#include <vector>

namespace {

const betty_symbol kPredicates[] = {{"reachable", 2}, {"door-reachable", 2}};
const betty_symbol kEffects[] = {{"walk", 2}, {"open-door", 2}};

class GridWorld : public betty::Plugin {
 public:
  void configure(const std::map<std::string, std::string>& options,
                 const std::vector<std::string>& objects) override {
    auto it = options.find("map");
    if (it == options.end()) it = options.find("world");
    if (it == options.end()) throw std::invalid_argument("needs option map=FILE (or --world FILE)");
    read_map(it->second);
    for (const std::string& name : objects) {
      int cell = -1;
      if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') {
        cell = places_[name[0] - 'a'];
      } else if (name.size() == 5 && name.compare(0, 4, "door") == 0 && name[4] >= '1' &&
                 name[4] <= '9') {
        cell = doors_[name[4] - '1'];
      }
      object_cell_.push_back(cell);
      object_door_.push_back(name.size() == 5 && name.compare(0, 4, "door") == 0 && cell >= 0
                                 ? door_index_[name[4] - '1']
                                 : -1);
    }
    if (auto f = options.find("forbid"); f != options.end()) {
      const std::string& v = f->second;
      if (v.size() != 3 || v[1] != '-') throw std::invalid_argument("forbid takes X-Y");
      forbid_from_ = static_cast<char>(std::tolower(static_cast<unsigned char>(v[0])));
      forbid_to_ = static_cast<char>(std::tolower(static_cast<unsigned char>(v[2])));
    }
    objects_ = objects;
  }

  std::string initial_world() override { return std::string(num_doors_, '0'); }

  bool predicate(uint32_t id, const int32_t* args, betty::World world) override {
    std::string w(world.bytes());
    if (id == 0) return distance(cell_of(args[0]), cell_of(args[1]), w) >= 0;
    return door_distance(cell_of(args[0]), args[1], w) >= 0;
  }

  void effect(uint32_t id, const int32_t* args, betty::World world, betty::Outcomes& out) override {
    std::string w(world.bytes());
    if (id == 0) {
      int d = distance(cell_of(args[0]), cell_of(args[1]), w);
      if (d > 0) out.add(w, d);  // no outcome: unreachable, or already there
      return;
    }
    int door = object_door_.at(args[1]);
    if (door < 0) throw std::invalid_argument(objects_[args[1]] + " is not a door of the map");
    if (w[door] == '1') return;  // already open
    int d = door_distance(cell_of(args[0]), args[1], w);
    if (d < 0) return;
    w[door] = '1';
    out.add(w, 2 * d);
  }

  bool check_transition(std::string_view action, const int32_t* args, size_t num_args, betty::World,
                        betty::World) override {
    if (!forbidden_walk(action, args, num_args)) return true;
    rejected_ = true;
    return false;
  }
  // The check does not look at the worlds: once it has rejected the walk, it knows it rejects
  // that walk in every world.
  bool known_rejection(std::string_view action, const int32_t* args, size_t num_args, betty::World,
                       betty::World) override {
    return rejected_ && forbidden_walk(action, args, num_args);
  }

 private:
  bool forbidden_walk(std::string_view action, const int32_t* args, size_t num_args) const {
    if (action != "walk" || num_args != 2 || !forbid_from_) return false;
    return objects_[args[0]] == std::string(1, forbid_from_) &&
           objects_[args[1]] == std::string(1, forbid_to_);
  }

  void read_map(const std::string& file) {
    std::ifstream in(file);
    if (!in) throw std::invalid_argument("cannot read the map " + file);
    std::vector<std::string> rows;
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == ';') continue;  // blank lines and comments
      rows.push_back(line);
    }
    if (rows.empty()) throw std::invalid_argument("the map " + file + " has no rows");
    height_ = static_cast<int>(rows.size());
    width_ = 0;
    for (const auto& r : rows) width_ = std::max(width_, static_cast<int>(r.size()));
    cells_.assign(static_cast<size_t>(width_) * height_, '#');
    places_.fill(-1);
    doors_.fill(-1);
    door_index_.fill(-1);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < static_cast<int>(rows[y].size()); ++x) {
        char c = rows[y][x];
        int cell = y * width_ + x;
        if (c == '#' || c == '.' || c == ' ') {
          cells_[cell] = c == ' ' ? '#' : c;
        } else if (c >= 'A' && c <= 'Z') {
          if (places_[c - 'A'] >= 0)
            throw std::invalid_argument(std::string("place ") + c + " is on the map twice");
          places_[c - 'A'] = cell;
          cells_[cell] = c;
        } else if (c >= '1' && c <= '9') {
          if (doors_[c - '1'] >= 0)
            throw std::invalid_argument(std::string("door ") + c + " is on the map twice");
          doors_[c - '1'] = cell;
          cells_[cell] = c;
        } else {
          throw std::invalid_argument(file + ":" + std::to_string(y + 1) + ":" +
                                      std::to_string(x + 1) + ": unknown map character '" +
                                      std::string(1, c) + "'");
        }
      }
    }
    for (int k = 0; k < 9; ++k) {
      if (doors_[k] >= 0) door_index_[k] = num_doors_++;
    }
  }

  int cell_of(int32_t object) const {
    int c = object_cell_.at(object);
    if (c < 0) throw std::invalid_argument("object " + objects_[object] + " is not on the map");
    return c;
  }

  bool passable(int cell, const std::string& w) const {
    char c = cells_[cell];
    if (c == '#') return false;
    if (c >= '1' && c <= '9') return w[door_index_[c - '1']] == '1';
    return true;
  }

  // Breadth-first search from `from`; calls done(cell, steps) for each reached cell until it
  // returns true.
  template <typename Done>
  int bfs(int from, const std::string& w, Done done) const {
    std::vector<int> dist(cells_.size(), -1);
    std::deque<int> queue{from};
    dist[from] = 0;
    while (!queue.empty()) {
      int c = queue.front();
      queue.pop_front();
      if (done(c)) return dist[c];
      int x = c % width_, y = c / width_;
      const std::array<std::pair<int, int>, 4> steps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
      for (auto [dx, dy] : steps) {
        int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
        int n = ny * width_ + nx;
        if (dist[n] >= 0 || !passable(n, w)) continue;
        dist[n] = dist[c] + 1;
        queue.push_back(n);
      }
    }
    return -1;
  }

  int distance(int from, int to, const std::string& w) const {
    return bfs(from, w, [&](int c) { return c == to; });
  }

  // Steps from `from` to a cell next to the door `door_object` (without passing the door).
  int door_distance(int from, int32_t door_object, const std::string& w) const {
    int door = cell_of(door_object);
    auto next_to = [&](int c) {
      int dx = c % width_ - door % width_, dy = c / width_ - door / width_;
      return std::abs(dx) + std::abs(dy) == 1;
    };
    return bfs(from, w, next_to);
  }

  int width_ = 0, height_ = 0, num_doors_ = 0;
  std::string cells_;
  std::array<int, 26> places_;
  std::array<int, 9> doors_, door_index_;
  std::vector<int> object_cell_, object_door_;
  std::vector<std::string> objects_;
  char forbid_from_ = 0, forbid_to_ = 0;
  bool rejected_ = false;  // the check has rejected the forbidden walk
};

}  // namespace

BETTY_PLUGIN(GridWorld, "gridworld", "1.0", BETTY_CAP_DETERMINISTIC, kPredicates, kEffects)
