// Small text helpers of the render library: numbers as the pictures write them, XML escaping.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace betty::render {

// A pixel coordinate with one decimal ("12.5", "-3", never "-0").
std::string num(double v);
// "x y" of a point.
std::string pt(const Eigen::Vector2d& p);
// Text safe inside XML elements and attribute values (& < > " ').
std::string xml_escape(std::string_view text);

}  // namespace betty::render
