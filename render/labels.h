// Labels of a storyboard view (render/storyboard.h): each name placed near what it names, where
// it covers no other label and, where there is room, none of the things drawn.
//
//   Labels labels(area, things);                  // px: where labels may go; what they avoid
//   labels.add("meat", meat_box, "#222", {.first = true});
//   labels.add("table", table_spot, "#6b5a45", {.italic = true});
//   svg += labels.svg();
//   labels.unplaced()                             // {"1 block-05", "block-17"}: for a key
//
// Placement is greedy: the labels asked for `first` (the actor and the bodies) in the order
// asked, then the others (the environment's named boxes). A label goes above what it names, else
// below, right, left, then farther above and below (up to ten lines; one placed away from the
// thing gets a leader line to it): first where it covers neither labels nor things, else where it
// covers no label. Where that fails, the same at a smaller size (9 px instead of 12), also in
// columns to the right and left of those places; then, at those places, a number in its
// place (1, 2, ... in the order asked), for a key to give the name after the
// number ("1 block-05"); a name without even room for its number is left to the key alone. No
// two labels or numbers overlap (measured as placed: 7/12 of the font size a character). The SVG
// comes in the order asked, and the same calls give the same SVG.
#pragma once

#include <string>
#include <vector>

#include "render/panel.h"

namespace betty::render {

struct LabelStyle {
  bool italic = false;
  bool first = false;  // placed before the others
};

class Labels {
 public:
  using Style = LabelStyle;

  // `area`: the px box labels stay in, 2 px inside its left, top and right edges.
  Labels(const Bounds2& area, std::vector<Bounds2> things)
      : area_(area), things_(std::move(things)) {}

  // A label of `text` for something whose px bounds are `near`.
  void add(std::string text, const Bounds2& near, const char* colour, Style style = {});

  // Places every label and returns the SVG: <text> elements (class "small" at the smaller size,
  // "number" for a number) and <line class="leader"> where one is placed away.
  std::string svg();
  // After svg(): the names with no room, in the order asked: "N name" where number N stands in
  // for it, "name" where not even that had room.
  const std::vector<std::string>& unplaced() const { return unplaced_; }

 private:
  struct Request {
    std::string text;
    Bounds2 near;
    const char* colour;
    Style style;
  };
  enum class Kind { kFull, kSmall, kNumber, kNone };
  struct Placed {
    Kind kind = Kind::kNone;
    Bounds2 box;
    double w = 0, h = 0;  // the box's size as asked for
  };

  std::vector<Placed> place_all();
  Placed place(const Request& r, size_t digits);
  // The first candidate near `near` (with `sides`, also those in columns right and left)
  // for a box w x h clear of the labels placed (and, with `avoid_things`, of the things); false
  // if none is.
  bool find(const Bounds2& near, double w, double h, bool sides, bool avoid_things,
            Bounds2& box) const;
  // The box at candidate `at` (its top left corner), kept in the area.
  Bounds2 box_at(const Eigen::Vector2d& at, double w, double h) const;
  bool clear_of_labels(const Bounds2& b) const;
  bool clear_of_things(const Bounds2& b) const;
  std::string label_svg(const Request& r, const Placed& p, int number) const;

  Bounds2 area_;
  std::vector<Bounds2> things_;
  std::vector<Request> requests_;
  std::vector<Bounds2> placed_;
  std::vector<std::string> unplaced_;
};

}  // namespace betty::render
