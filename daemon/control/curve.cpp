#include "brake/control/curve.hpp"

#include <stdexcept>

namespace brake::control {

Curve::Curve(std::initializer_list<Point> points) {
  if (!assign(std::span(points.begin(), points.size()))) throw std::invalid_argument("invalid curve");
}

bool Curve::assign(std::span<const Point> points) {
  if (points.size() > kMaxPoints) return false;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (!(points[i].x > points[i - 1].x)) return false;
  size_ = points.size();
  for (std::size_t i = 0; i < size_; ++i) points_[i] = points[i];
  for (std::size_t i = 1; i < size_; ++i)
    slopes_[i] = (points_[i].y - points_[i - 1].y) / (points_[i].x - points_[i - 1].x);
  return true;
}

double Curve::operator()(double x) const noexcept {
  if (size_ == 0) return 0.0;
  if (x <= points_[0].x) return points_[0].y;
  for (std::size_t i = 1; i < size_; ++i)
    if (x <= points_[i].x) return points_[i - 1].y + slopes_[i] * (x - points_[i - 1].x);
  return points_[size_ - 1].y;
}

}  // namespace brake::control
