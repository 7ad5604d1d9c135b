#pragma once
// A piecewise-linear table y(x) with fixed capacity: brake-level deceleration
// curves (paper Table 1) and ED capability against speed. No heap.
#include <array>
#include <cstddef>
#include <initializer_list>
#include <span>

namespace brake::control {

class Curve {
 public:
  static constexpr std::size_t kMaxPoints = 16;
  struct Point {
    double x;
    double y;
  };

  Curve() = default;
  Curve(std::initializer_list<Point> points);
  // False when there are more than kMaxPoints or x does not increase strictly.
  bool assign(std::span<const Point> points);
  // Linear between points, held constant outside them.
  double operator()(double x) const noexcept;
  std::span<const Point> points() const noexcept { return {points_.data(), size_}; }
  bool empty() const noexcept { return size_ == 0; }

 private:
  std::array<Point, kMaxPoints> points_{};
  // slopes_[i]: dy/dx from point i-1 to point i, once per assign(): the
  // plant looks curves up every simulated millisecond, and a division is
  // the longest step on its critical path.
  std::array<double, kMaxPoints> slopes_{};
  std::size_t size_ = 0;
};

}  // namespace brake::control
