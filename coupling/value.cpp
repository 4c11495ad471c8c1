#include "coupling/value.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

namespace nmmkit::coupling {

Value Value::constant(double v) {
  Value r;
  r.constant_ = v;
  return r;
}

Value Value::table(std::vector<std::pair<double, double>> points) {
  if (points.empty()) return constant(0);
  std::stable_sort(points.begin(), points.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  auto shared = std::make_shared<const std::vector<std::pair<double, double>>>(std::move(points));
  Value r = of_time([shared](double t) {
    const auto& p = *shared;
    if (t < p.front().first || t > p.back().first) return 0.0;
    auto hi = std::upper_bound(p.begin(), p.end(), t,
                               [](double v, const auto& q) { return v < q.first; });
    if (hi == p.end()) return p.back().second;
    auto lo = hi - 1;
    const double s = (t - lo->first) / (hi->first - lo->first);
    return lo->second + s * (hi->second - lo->second);
  });
  r.table_ = std::move(shared);
  return r;
}

double Value::shortest_ramp(double t0, double t1) const {
  double shortest = std::numeric_limits<double>::infinity();
  if (!table_) return shortest;
  const auto& p = *table_;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const double a = p[i].first, b = p[i + 1].first;
    if (!(b > a) || p[i].second == p[i + 1].second || b <= t0 || a >= t1) continue;
    shortest = std::min(shortest, b - a);
  }
  return shortest;
}

Value Value::of_time(std::function<double(double)> f) {
  Value r;
  r.kind_ = Kind::Time;
  r.fn_ = [f = std::move(f)](double t, double, double) { return f(t); };
  return r;
}

Value Value::of_time_and_position(Fn f) {
  Value r;
  r.kind_ = Kind::Position;
  r.fn_ = std::move(f);
  return r;
}

double Value::operator()(double t, double x, double y) const {
  return kind_ == Kind::Constant ? constant_ : fn_(t, x, y);
}

}  // namespace nmmkit::coupling
