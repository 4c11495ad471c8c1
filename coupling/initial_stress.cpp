#include "coupling/initial_stress.hpp"

#include <algorithm>

#include "common/format.hpp"
#include "common/input_error.hpp"

namespace nmmkit::coupling {

Eigen::Vector3d initial_stress_at(const InitialStress& s, const Vec2& x, double rho, const Vec2& gravity) {
  Eigen::Vector3d sigma(s.sxx(0, x.x(), x.y()), s.syy(0, x.x(), x.y()), s.sxy(0, x.x(), x.y()));
  if (s.lithostatic) {
    const double depth = std::max(0.0, s.lithostatic->surface - x.y());
    const double vertical = rho * gravity.y() * depth;  // Pa, < 0: compression
    sigma[0] += s.lithostatic->k0 * vertical;
    sigma[1] += vertical;
  }
  return sigma;
}

void check_initial_stress(const InitialStress& s, const Vec2& gravity) {
  if (s.lithostatic && !(gravity.x() == 0 && gravity.y() < 0))
    throw InputError("stress.initial{ lithostatic = ... } needs gravity pointing down -y, e.g. model.new{ gravity = "
                     "{0, -9.81} }; got gravity = {" + fmt_g(gravity.x()) + ", " + fmt_g(gravity.y()) +
                         "} (for another direction give the components as functions of x, y)",
                     s.line);
}

}  // namespace nmmkit::coupling
