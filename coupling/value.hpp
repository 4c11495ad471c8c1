#pragma once
// A load value: a number, a function of time t (s), or a function of time and position
// f(t, x, y). The deck makes these from numbers, Lua functions or {t, value} tables.
#include <functional>
#include <memory>
#include <vector>

namespace nmmkit::coupling {

class Value {
 public:
  using Fn = std::function<double(double t, double x, double y)>;

  Value() = default;  // zero
  static Value constant(double v);
  /// Piecewise-linear in time through (t_i, v_i), zero outside [t_0, t_n].
  static Value table(std::vector<std::pair<double, double>> points);
  static Value of_time(std::function<double(double t)> f);
  static Value of_time_and_position(Fn f);

  double operator()(double t, double x = 0, double y = 0) const;
  bool is_constant() const { return kind_ == Kind::Constant; }
  /// The shortest time (s) over which a {t, value} table changes, among its segments that
  /// reach into [t0, t1]: the time scale a step must resolve to follow the load. Segments
  /// of zero length (a deliberate jump) and constant ones do not count. Infinity for a
  /// number or a function (a function states no time scale).
  double shortest_ramp(double t0, double t1) const;
  bool depends_on_position() const { return kind_ == Kind::Position; }

 private:
  enum class Kind { Constant, Time, Position };
  Kind kind_ = Kind::Constant;
  double constant_ = 0;
  Fn fn_;
  std::shared_ptr<const std::vector<std::pair<double, double>>> table_;  // a table's points, by time
};

}  // namespace nmmkit::coupling
