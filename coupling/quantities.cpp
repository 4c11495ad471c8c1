// Energies and the point and whole-model quantities of history.add.
#include <stdexcept>

#include "coupling/adaptive.hpp"
#include "coupling/disc_probe.hpp"
#include "coupling/external_force.hpp"
#include "coupling/fracture.hpp"
#include "coupling/stepper.hpp"

namespace nmmkit::coupling {

double Stepper::strain_energy() const {
  double energy = 0;
  for (Id e = 0; e < m_.n_elements(); ++e) {
    const Eigen::Vector3d eps = m_.space->strain(e, m_.displacement);
    energy += 0.5 * eps.dot(m_.element_D[e] * eps) * m_.space->area(e) * m_.scene->thickness;
  }
  return energy;
}

double Stepper::kinetic_energy() const {
  const Eigen::VectorXd& v = m_.velocity;
  if (explicit_mode_ && mexp_.size() == v.size()) return 0.5 * (mexp_.array() * v.array().square()).sum();
  return sys_.kinetic_energy(last_mass_lumped_, v);
}

double Stepper::spring_energy() const {
  // ½ (D − ū)ᵀ K (D − ū) = ½ Dᵀ K D − Dᵀ P(t) + ½ t ∫ k ū² ds over the total displacement
  // D (the springs held their force through reset_displacement).
  const Eigen::VectorXd& D = total();
  double e = sys_.spring_energy(D);
  if (force_) {
    pull_.setZero(D.size());
    force_->add_pull(m_.time, pull_);
    e += force_->pull_energy(m_.time) - D.dot(pull_);
  }
  return e;
}

double Stepper::energy_error() const {
  const StageReport::Energy& E = budget_;
  if (!explicit_mode_) return E.closing;  // the last explicit stage's, as it ended
  return E.start + E.external -
         (kinetic_energy() + E.internal + explicit_totals_.stored + explicit_totals_.fracture + spring_energy() +
          E.friction + E.contact_dashpots +
          E.damping + E.radiated);
}

double Stepper::probe(const HistoryProbe& p) const {
  const std::string& q = p.quantity;
  if (p.element >= 0) {
    auto component = [&](const Eigen::VectorXd& field) {
      const Vec2 u = m_.space->displacement(p.element, p.point, field);
      return q.back() == 'x' ? u.x() : u.y();
    };
    if (q == "displacement_x" || q == "displacement_y") return component(m_.displacement);
    if (q == "velocity_x" || q == "velocity_y") return component(m_.velocity);
    if (q == "acceleration_x" || q == "acceleration_y") return component(m_.acceleration);
    if (q.rfind("stress_", 0) == 0) {
      // Over a disc: the mean of the particles and elements in it (disc_probe.hpp). At
      // the point: a PNMM element's particle holding the point (the nearest).
      const std::optional<Eigen::Vector3d> mean =
          p.radius > 0 ? disc_mean_stress(m_, p) : std::optional<Eigen::Vector3d>();
      const Id particle = m_.element_method[p.element] == 1 ? nearest_particle(m_, p.element, p.point) : -1;
      const Eigen::Vector3d& sigma = mean ? *mean : particle >= 0 ? m_.pnmm.stress[particle] : m_.stress[p.element];
      if (q == "stress_xx") return sigma[0];
      if (q == "stress_yy") return sigma[1];
      if (q == "stress_xy") return sigma[2];
    }
  }
  if (p.wall >= 0 && p.wall < static_cast<Id>(m_.pnmm.wall_force.size())) {
    if (q == "wall_force_x") return m_.pnmm.wall_force[p.wall].x();
    if (q == "wall_force_y") return m_.pnmm.wall_force[p.wall].y();
  }
  if (q == "strain_energy") return strain_energy();
  if (q == "kinetic_energy") return kinetic_energy();
  // The explicit stage's budget, since the stage start (StageReport::Energy).
  if (q == "external_work") return budget_.external;
  if (q == "internal_work") return budget_.internal;
  if (q == "contact_energy") return explicit_mode_ ? explicit_totals_.stored : budget_.contact;
  if (q == "friction_work") return budget_.friction;
  if (q == "fracture_work") return explicit_mode_ ? explicit_totals_.fracture : budget_.fracture;
  if (q == "dashpot_work") return budget_.contact_dashpots;
  if (q == "damping_work") return budget_.damping;
  if (q == "radiated_work") return budget_.radiated;
  if (q == "energy_error") return energy_error();
  if (q == "broken_links" || q == "broken_links_tension" || q == "broken_links_shear" || q == "crack_length" ||
      q == "damaged_area") {
    if (m_.pnmm.empty()) return 0.0;
    const pnmm::LinkMeasures& c = link_measures_.of(m_.pnmm.links, m_.pnmm.particles);
    if (q == "broken_links") return static_cast<double>(c.broken);
    if (q == "broken_links_tension") return static_cast<double>(c.tension);
    if (q == "broken_links_shear") return static_cast<double>(c.shear);
    if (q == "crack_length") return c.crack_length;
    return c.damaged_area;
  }
  // zone.adaptive: the near field's extent.
  if (q == "pnmm_area") return pnmm_area(m_);
  if (q == "converted_elements") return static_cast<double>(m_.pnmm.adaptive.converted);
  throw std::invalid_argument("history quantity '" + q + "' is not available in this version");
}

}  // namespace nmmkit::coupling
