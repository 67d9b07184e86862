// Labels of a storyboard view (render/storyboard.h): each name placed near what it names, where
// it overlaps no label placed before it and, where there is room, none of the things drawn.
//
//   Labels labels(area, things);                 // px: where labels may go; what they avoid
//   svg += labels.place("meat", meat_box, "#222");
//
// A label goes above what it names, else below, right, left, then farther above and below (up to
// ten lines); one placed away from the thing gets a leader line to it. The placement is greedy
// in the order of the calls, so the same calls give the same SVG.
#pragma once

#include <string>
#include <vector>

#include "render/panel.h"

namespace betty::render {

class Labels {
 public:
  // `area`: the px box labels stay in, 2 px inside its left, top and right edges.
  Labels(const Bounds2& area, std::vector<Bounds2> things)
      : area_(area), things_(std::move(things)) {}
  // A label of `text` for something whose px bounds are `near`; returns its SVG (a <text>, and a
  // <line class="leader"> where it is placed away).
  std::string place(const std::string& text, const Bounds2& near, const char* colour,
                    bool italic = false);

 private:
  // The label's box at candidate `at` (its top left corner), kept in the area.
  Bounds2 box_at(const Eigen::Vector2d& at, double w, double h) const;
  bool clear_of_labels(const Bounds2& b) const;
  bool clear_of_things(const Bounds2& b) const;

  Bounds2 area_;
  std::vector<Bounds2> things_;
  std::vector<Bounds2> placed_;
};

}  // namespace betty::render
