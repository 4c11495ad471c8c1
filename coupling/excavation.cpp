#include "coupling/excavation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "coupling/adaptive.hpp"
#include "coupling/pnmm_build.hpp"
#include "geometry/polygon.hpp"
#include "pnmm/strength.hpp"

namespace nmmkit::coupling {
namespace {

bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  auto cross = [](const Vec2& u, const Vec2& v, const Vec2& w) {
    return (v.x() - u.x()) * (w.y() - u.y()) - (v.y() - u.y()) * (w.x() - u.x());
  };
  const double d1 = cross(a, b, p), d2 = cross(b, c, p), d3 = cross(c, a, p);
  return !((d1 < 0 || d2 < 0 || d3 < 0) && (d1 > 0 || d2 > 0 || d3 > 0));
}

/// For each element of the excavated model, the element of the old model it is a part
/// of: the one on the same mesh triangle whose atoms hold a point of it (the only one on
/// that triangle unless a joint cuts it).
std::vector<Id> old_elements(const Model& old, const Model& neu) {
  std::vector<std::vector<Id>> on_triangle(old.cut.mesh.triangles.size());
  for (Id e = 0; e < old.n_elements(); ++e) on_triangle[old.cut.elements[e].triangle].push_back(e);
  std::vector<Id> out(neu.n_elements(), -1);
  for (Id e = 0; e < neu.n_elements(); ++e) {
    const auto& el = neu.cut.elements[e];
    const auto& candidates = on_triangle[el.triangle];
    if (candidates.empty()) throw std::logic_error("excavate: an element on a triangle the old model did not use");
    out[e] = candidates.front();
    if (candidates.size() == 1) continue;
    const Vec2 x = geometry::moments(neu.cut.atoms[el.atoms.front()].ring).centroid();
    for (Id c : candidates)
      for (Id a : old.cut.elements[c].atoms)
        if (geometry::contains(old.cut.atoms[a].ring, x)) out[e] = c;
  }
  return out;
}

/// Of the particles `ids` of `P` (their nodes on `vertices`), the one whose triangle holds
/// x (the nearest centroid if rounding puts x on no triangle; -1 if none).
template <class Ids>
Id particle_at(const pnmm::Particles& P, const std::vector<Vec2>& vertices, const Ids& ids, const Vec2& x) {
  Id best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (Id p : ids) {
    const auto& n = P.nodes[p];
    if (in_triangle(x, vertices[n[0]], vertices[n[1]], vertices[n[2]])) return p;
    const double d2 = (P.centroid[p] - x).squaredNorm();
    if (d2 < best_d2) best = p, best_d2 = d2;
  }
  return best;
}

/// The old particle of element `e_old` whose triangle holds x.
Id old_particle(const PnmmState& z, Id e_old, const Vec2& x) {
  return particle_at(z.particles, z.particles.vertices, z.topology.element_particles[e_old], x);
}

/// The ids begin..end − 1.
struct IdRange {
  Id b, e;
  struct It {
    Id i;
    Id operator*() const { return i; }
    It& operator++() { return ++i, *this; }
    bool operator!=(const It& o) const { return i != o.i; }
  };
  It begin() const { return {b}; }
  It end() const { return {e}; }
};

/// The excavated model's waiting particles (zone.adaptive) take the draws (modulus,
/// strength) of the rock they were part of: the old model's waiting particle there, or
/// its particle if that element had converted; then each waiting element's D̄ and
/// weakest strength follow them (a new build draws by particle index, and the hole
/// shifts the indices).
void carry_waiting_draws(const PnmmState& zo, const std::vector<Id>& element_old, Model& m) {
  AdaptiveZones& A = m.pnmm.adaptive;
  const AdaptiveZones& Ao = zo.adaptive;
  pnmm::Particles& R = A.reserve;
  for (Id r = 0; r < R.size(); ++r) {
    // AdaptiveZones and PnmmState hold the draws under the same names.
    auto take = [&](const auto& from, Id q) {
      if (q < 0) return;
      A.D[r] = from.D[q], A.E[r] = from.E[q], A.rho[r] = from.rho[q], A.strength[r] = from.strength[q];
    };
    const Id e_old = element_old[R.element[r]];
    const Vec2 x = R.centroid[r];
    if (e_old < static_cast<Id>(Ao.zone.size()) && Ao.zone[e_old] >= 0)
      take(Ao, particle_at(Ao.reserve, zo.particles.vertices, IdRange{Ao.reserve.begin(e_old), Ao.reserve.end(e_old)}, x));
    else if (!zo.topology.element_particles[e_old].empty())
      take(zo, old_particle(zo, e_old, x));
  }
  for (Id e : A.waiting)
    if (R.end(e) > R.begin(e)) m.pnmm.element_strength[e] = pnmm::weakest_strength(A.strength, R.begin(e), R.end(e));
  refresh_waiting_stiffness(m);
}

double total_area(const Model& m) {
  double a = 0;
  for (Id e = 0; e < m.n_elements(); ++e) a += m.space->area(e);
  return a;
}

}  // namespace

int next_excavation(const Scene& deck, int index) {
  for (int i = index + 1; i < static_cast<int>(deck.stages.size()); ++i)
    if (deck.stages[i].kind == Stage::Kind::Excavate) return i;
  return std::numeric_limits<int>::max();
}

Simulation start_simulation(const Scene& deck, const Logger& log) {
  Simulation sim;
  sim.deck = &deck;
  sim.model = build_model(deck, log, ModelSpan{0, next_excavation(deck, -1)});
  sim.stepper = std::make_unique<Stepper>(*sim.model, log);
  return sim;
}

void excavate(Simulation& sim, int index, const Logger& log) {
  const Scene& deck = *sim.deck;
  const Stage& stage = deck.stages.at(index);
  if (stage.kind != Stage::Kind::Excavate) throw std::logic_error("excavate: not an excavation stage");
  const Excavation& ex = stage.excavation;
  Model& old = *sim.model;
  if (!old.pnmm.empty() && (old.pnmm.n_broken(pnmm::LinkState::Tension) + old.pnmm.n_broken(pnmm::LinkState::Shear) > 0))
    throw InputError("model.excavate after PNMM links have broken is not supported (fracture has split covers "
                     "the excavation cannot follow): excavate before the stage that fractures, or make the "
                     "opening a geom.hole",
                     stage.line);

  // The excavated scene: the one so far with the outline as one more hole.
  auto scene = std::make_unique<Scene>(*old.scene);
  scene->domain.holes.push_back(ex.outline);
  std::unique_ptr<Model> neu = build_model(*scene, log, ModelSpan{index, next_excavation(deck, index)});
  Model& m = *neu;

  // Part by part: elements, covers, particles.
  const std::vector<Id> element_old = old_elements(old, m);
  std::vector<Id> cover_old(m.cut.covers.size(), -1);
  for (Id e = 0; e < m.n_elements(); ++e)
    for (int k = 0; k < 3; ++k) cover_old[m.space->covers(e)[k]] = old.space->covers(element_old[e])[k];
  // A force on an old cover goes to one new cover only (the hole may split a patch in two).
  std::vector<char> force_taken(old.cut.covers.size(), 0);
  auto carry = [&](const Eigen::VectorXd& from, Eigen::VectorXd& to, bool force) {
    to.setZero(m.n_dofs());
    for (size_t c = 0; c < cover_old.size(); ++c) {
      const Id o = cover_old[c];
      if (o < 0) continue;
      if (force && force_taken[o]) continue;
      to.segment<2>(2 * static_cast<Eigen::Index>(c)) = from.segment<2>(2 * o);
      if (force) force_taken[o] = 1;
    }
  };
  carry(old.displacement, m.displacement, false);
  carry(old.velocity, m.velocity, false);
  carry(old.acceleration, m.acceleration, false);
  Eigen::VectorXd reset_offset;
  carry(sim.stepper->reset_offset(), reset_offset, false);
  // The locked force is the reactions that removed fixities left as loads plus, for the
  // active fixities, their spring force at each reset (−K_p reset_offset, which they
  // keep carrying). The reactions go over as they are; the springs' part is made again
  // on the new fixity pieces: one the excavation took away carries nothing any more.
  Eigen::VectorXd kept = old.locked_penalty_force;
  {
    Eigen::VectorXd springs = Eigen::VectorXd::Zero(old.n_dofs());
    sim.stepper->add_active_spring_forces(sim.stepper->reset_offset(), springs);
    kept -= springs;
  }
  carry(kept, m.locked_penalty_force, true);
  for (Id e = 0; e < m.n_elements(); ++e) m.stress[e] = old.stress[element_old[e]];
  if (!m.pnmm.empty()) {
    PnmmState& z = m.pnmm;
    const PnmmState& zo = old.pnmm;
    for (Id p = 0; p < z.particles.size(); ++p) {
      const Id e_old = element_old[z.particles.element[p]];
      const Id q = zo.topology.element_particles[e_old].empty() ? -1 : old_particle(zo, e_old, z.particles.centroid[p]);
      if (q < 0) continue;  // an element that was NMM before: its zone is the deck's, so this does not happen
      z.D[p] = zo.D[q];
      z.E[p] = zo.E[q];
      z.rho[p] = zo.rho[q];
      z.strength[p] = zo.strength[q];
      z.stress[p] = zo.stress[q];
      z.strain[p] = zo.strain[q];
      z.strain_rate[p] = zo.strain_rate[q];
    }
    refresh_link_strengths(m);
    for (Id e = 0; e < m.n_elements(); ++e) {
      refresh_pnmm_element(m, e);
      // The weakest strength of the carried particles (the build took the new draw's),
      // and the fracture damping where it was on (coupling/damping_onset.hpp).
      if (e < static_cast<Id>(z.element_strength.size()) && z.particles.end(e) > z.particles.begin(e))
        z.element_strength[e] = pnmm::weakest_strength(z.strength, z.particles.begin(e), z.particles.end(e));
      const Id e_old = element_old[e];
      if (e < static_cast<Id>(z.damped.size()) && e_old >= 0 && e_old < static_cast<Id>(zo.damped.size()))
        z.damped[e] = zo.damped[e_old];
    }
    if (z.adaptive.any_waiting()) carry_waiting_draws(zo, element_old, m);
  }
  m.time = old.time;

  // What the removed rock did on what stays: the new out-of-balance force less the old
  // one (carried), held and relaxed over `relax`, or released at once.
  const Eigen::VectorXd r_old = sim.stepper->out_of_balance(old.time);
  auto stepper = std::make_unique<Stepper>(m, log);
  stepper->set_reset_offset(reset_offset);
  stepper->add_active_spring_forces(reset_offset, m.locked_penalty_force);
  if (ex.relax > 0) {
    std::fill(force_taken.begin(), force_taken.end(), 0);
    Eigen::VectorXd r_old_new;
    carry(r_old, r_old_new, true);
    Model::ExcavationHold hold;
    hold.force = r_old_new - stepper->out_of_balance(m.time);
    hold.start = m.time;
    hold.duration = ex.relax;
    hold.line = stage.line;
    m.excavation_hold = std::move(hold);
  }

  if (log) {
    const double removed = total_area(old) - total_area(m);
    std::string msg = "excavation '" + ex.outline.name + "' (line " + std::to_string(stage.line) + "): " +
                      fmt_g(removed) + " m² of rock removed; " + std::to_string(m.n_elements()) + " elements (" +
                      std::to_string(old.n_elements()) + " before), " + std::to_string(m.n_dofs()) + " dofs";
    if (!m.pnmm.empty() || !old.pnmm.empty())
      msg += ", " + std::to_string(m.pnmm.particles.size()) + " particles (" +
             std::to_string(old.pnmm.particles.size()) + " before)";
    msg += ex.relax > 0 ? "; its surface tractions go over " + fmt_g(ex.relax) + " s" : "; released at once";
    log(LogLevel::Info, msg);
    if (m.cut.n_blocks > old.cut.n_blocks)
      log(LogLevel::Warn, "excavation '" + ex.outline.name + "' (line " + std::to_string(stage.line) + ") cut off " +
                              std::to_string(m.cut.n_blocks - old.cut.n_blocks) +
                              " blocks of rock from the rest (a static stage needs each held)");
  }
  sim.scenes.push_back(std::move(scene));
  sim.stepper = std::move(stepper);  // the old stepper points into the old model: it goes first
  sim.model = std::move(neu);
}

}  // namespace nmmkit::coupling
