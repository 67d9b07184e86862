#include "render/labels.h"

#include <algorithm>

#include "render/svg.h"

namespace betty::render {

namespace {

constexpr double kFont = 12, kCharWidth = 7.0;

// Where a label w x h px may go near `near`, best first (top left corners): above, below, right,
// left, then farther above and below, a line at a time.
std::vector<Eigen::Vector2d> candidates(const Bounds2& near, double w, double h) {
  Eigen::Vector2d c = near.centre();
  std::vector<Eigen::Vector2d> at = {{c.x() - w / 2, near.y0 - 3 - h},
                                     {c.x() - w / 2, near.y1 + 3},
                                     {near.x1 + 4, c.y() - h / 2},
                                     {near.x0 - 4 - w, c.y() - h / 2}};
  for (int k = 1; k <= 10; ++k) {
    at.push_back({c.x() - w / 2, near.y0 - 3 - h - k * h});
    at.push_back({c.x() - w / 2, near.y1 + 3 + k * h});
  }
  return at;
}

// A leader line from the label's edge nearest the thing to the thing's centre.
std::string leader(const Bounds2& label, const Eigen::Vector2d& to, const char* colour) {
  Eigen::Vector2d mid = label.centre();
  Eigen::Vector2d from(mid.x(), mid.y() < to.y() ? label.y1 : label.y0);
  return "<line class=\"leader\" x1=\"" + num(from.x()) + "\" y1=\"" + num(from.y()) + "\" x2=\"" +
         num(to.x()) + "\" y2=\"" + num(to.y()) + "\" stroke=\"" + colour +
         "\" stroke-width=\"0.8\" stroke-opacity=\"0.7\"/>";
}

}  // namespace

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

std::string Labels::place(const std::string& text, const Bounds2& near, const char* colour,
                          bool italic) {
  const double w = kCharWidth * static_cast<double>(text.size()) + 4, h = kFont + 3;
  const std::vector<Eigen::Vector2d> at = candidates(near, w, h);
  // The first candidate clear of labels and things, else the first clear of labels, else the
  // first.
  size_t pick = at.size();
  for (size_t i = 0; i < at.size() && pick == at.size(); ++i)
    if (clear_of_labels(box_at(at[i], w, h)) && clear_of_things(box_at(at[i], w, h))) pick = i;
  for (size_t i = 0; i < at.size() && pick == at.size(); ++i)
    if (clear_of_labels(box_at(at[i], w, h))) pick = i;
  if (pick == at.size()) pick = 0;
  const Bounds2 chosen = box_at(at[pick], w, h);
  placed_.push_back(chosen);

  std::string out;
  const Eigen::Vector2d mid = chosen.centre(), c = near.centre();
  const bool adjacent = mid.x() + 1 >= near.x0 - w / 2 && mid.x() - 1 <= near.x1 + w / 2 &&
                        mid.y() >= near.y0 - 1.5 * h - 4 && mid.y() <= near.y1 + 1.5 * h + 4;
  if (!adjacent) out += leader(chosen, c, colour);
  out += "<text x=\"" + num(chosen.x0 + 2) + "\" y=\"" + num(chosen.y1 - 3.5) + "\" fill=\"" +
         colour + "\"" + (italic ? " font-style=\"italic\"" : "") + ">" + xml_escape(text) +
         "</text>";
  return out;
}

}  // namespace betty::render
