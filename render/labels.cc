#include "render/labels.h"

#include <algorithm>
#include <tuple>

#include "render/svg.h"

namespace betty::render {

namespace {

// Sizes in px: a character is taken as 7/12 of the font size wide (DejaVu Sans, the pictures'
// font, averages a little less), a label 4 px wider than its text and 3 px taller than its font.
constexpr double kFont = 12, kSmallFont = 9;

double text_width(size_t chars, double font) {
  return font * 7.0 / 12.0 * static_cast<double>(chars) + 4;
}

// Where a label w x h px may go near `near`, best first (top left corners): above, below, right,
// left, then farther above and below, a line at a time; `sides`: then also in three columns to
// the right and to the left of those, each a label's width and 4 px over, a line at a time up and
// down.
std::vector<Eigen::Vector2d> candidates(const Bounds2& near, double w, double h, bool sides) {
  Eigen::Vector2d c = near.centre();
  std::vector<Eigen::Vector2d> at = {{c.x() - w / 2, near.y0 - 3 - h},
                                     {c.x() - w / 2, near.y1 + 3},
                                     {near.x1 + 4, c.y() - h / 2},
                                     {near.x0 - 4 - w, c.y() - h / 2}};
  for (int k = 1; k <= 10; ++k) {
    at.push_back({c.x() - w / 2, near.y0 - 3 - h - k * h});
    at.push_back({c.x() - w / 2, near.y1 + 3 + k * h});
  }
  for (int j = 1; sides && j <= 3; ++j)
    for (int k = 0; k <= 10; ++k)
      for (double x : {c.x() - w / 2 + j * (w + 4), c.x() - w / 2 - j * (w + 4)})
        for (double dy : {-k * h, k * h}) {
          at.push_back({x, c.y() - h / 2 + dy});
          if (k == 0) break;
        }
  return at;
}

// A leader line from a label placed away from the thing it names to the thing's centre; none
// where the label is next to it.
std::string leader(const Bounds2& label, double w, double h, const Bounds2& near,
                   const char* colour) {
  const Eigen::Vector2d mid = label.centre(), to = near.centre();
  const bool adjacent = mid.x() + 1 >= near.x0 - w / 2 && mid.x() - 1 <= near.x1 + w / 2 &&
                        mid.y() >= near.y0 - 1.5 * h - 4 && mid.y() <= near.y1 + 1.5 * h + 4;
  if (adjacent) return "";
  Eigen::Vector2d from(mid.x(), mid.y() < to.y() ? label.y1 : label.y0);
  return "<line class=\"leader\" x1=\"" + num(from.x()) + "\" y1=\"" + num(from.y()) + "\" x2=\"" +
         num(to.x()) + "\" y2=\"" + num(to.y()) + "\" stroke=\"" + colour +
         "\" stroke-width=\"0.8\" stroke-opacity=\"0.7\"/>";
}

}  // namespace

void Labels::add(std::string text, const Bounds2& near, const char* colour, Style style) {
  requests_.push_back({std::move(text), near, colour, style});
}

Bounds2 Labels::box_at(const Eigen::Vector2d& at, double w, double h) const {
  Bounds2 b;
  b.x0 = std::clamp(at.x(), area_.x0 + 2, area_.x1 - w - 2);
  b.y0 = std::clamp(at.y(), area_.y0 + 2, area_.y1 - h);
  b.x1 = b.x0 + w;
  b.y1 = b.y0 + h;
  return b;
}

bool Labels::clear_of_labels(const Bounds2& b) const {
  return std::none_of(placed_.begin(), placed_.end(),
                      [&](const Bounds2& p) { return p.overlaps(b); });
}

bool Labels::clear_of_things(const Bounds2& b) const {
  return std::none_of(things_.begin(), things_.end(),
                      [&](const Bounds2& p) { return p.overlaps(b); });
}

bool Labels::find(const Bounds2& near, double w, double h, bool sides, bool avoid_things,
                  Bounds2& box) const {
  for (const Eigen::Vector2d& at : candidates(near, w, h, sides)) {
    Bounds2 b = box_at(at, w, h);
    if (clear_of_labels(b) && (!avoid_things || clear_of_things(b))) {
      box = b;
      return true;
    }
  }
  return false;
}

Labels::Placed Labels::place(const Request& r, size_t digits) {
  const size_t n = r.text.size();
  Placed p;
  for (auto [kind, w, h] : {std::tuple{Kind::kFull, text_width(n, kFont), kFont + 3},
                            {Kind::kSmall, text_width(n, kSmallFont), kSmallFont + 3},
                            {Kind::kNumber, text_width(digits, kSmallFont), kSmallFont + 3}}) {
    const bool sides = kind != Kind::kFull;
    if (find(r.near, w, h, sides, true, p.box) || find(r.near, w, h, sides, false, p.box)) {
      p.kind = kind;
      p.w = w;
      p.h = h;
      return p;
    }
  }
  return p;
}

std::vector<Labels::Placed> Labels::place_all() {
  placed_.clear();
  const size_t digits = std::to_string(requests_.size()).size();
  std::vector<Placed> out(requests_.size());
  for (bool first : {true, false}) {
    for (size_t i = 0; i < requests_.size(); ++i) {
      if (requests_[i].style.first != first) continue;
      out[i] = place(requests_[i], digits);
      if (out[i].kind != Kind::kNone) placed_.push_back(out[i].box);
    }
  }
  return out;
}

// One placed label: its leader line where it is away from the thing, and its text (or number).
std::string Labels::label_svg(const Request& r, const Placed& p, int number) const {
  const bool full = p.kind == Kind::kFull, small = p.kind == Kind::kSmall;
  std::string out = leader(p.box, p.w, p.h, r.near, r.colour);
  out += std::string("<text") +
         (full    ? ""
          : small ? " class=\"small\""
                  : " class=\"number\"") +
         " x=\"" + num(p.box.x0 + 2) + "\" y=\"" + num(p.box.y1 - (full ? 3.5 : 2.5)) +
         "\" fill=\"" + r.colour + "\"" + (full ? "" : " font-size=\"9\"") +
         (small || full ? "" : " font-weight=\"bold\"") +
         (r.style.italic ? " font-style=\"italic\"" : "") + ">" +
         xml_escape(full || small ? r.text : std::to_string(number)) + "</text>";
  return out;
}

std::string Labels::svg() {
  const std::vector<Placed> placed = place_all();
  std::string out;
  unplaced_.clear();
  int number = 0;
  for (size_t i = 0; i < requests_.size(); ++i) {
    if (placed[i].kind == Kind::kNumber)
      unplaced_.push_back(std::to_string(++number) + " " + requests_[i].text);
    if (placed[i].kind == Kind::kNone) unplaced_.push_back(requests_[i].text);
    if (placed[i].kind != Kind::kNone) out += label_svg(requests_[i], placed[i], number);
  }
  return out;
}

}  // namespace betty::render
