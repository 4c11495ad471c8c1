#include "coupling/model_state.hpp"

#include <stdexcept>
#include <string>

#include "coupling/adaptive.hpp"
#include "coupling/fracture.hpp"

namespace nmmkit::coupling {
namespace {

[[noreturn]] void misfit(const std::string& what) {
  throw std::runtime_error("checkpoint does not fit the model this deck builds: " + what);
}

template <class V>
void get_sized(ArchiveReader& in, V& v, size_t size, const char* what) {
  in.get(v);
  if (static_cast<size_t>(v.size()) != size)
    misfit(std::string(what) + " has " + std::to_string(v.size()) + " entries, the model " + std::to_string(size));
}

template <class Conditions>
void put_active(ArchiveWriter& out, const Conditions& cs) {
  std::vector<std::uint8_t> on;
  for (const auto& c : cs) on.push_back(c.active);
  out.put(on);
}

template <class Conditions>
void get_active(ArchiveReader& in, Conditions& cs) {
  std::vector<std::uint8_t> on;
  get_sized(in, on, cs.size(), "the conditions' switches");
  for (size_t i = 0; i < cs.size(); ++i) cs[i].active = on[i] != 0;
}

}  // namespace

void replay_topology(Model& m, const std::vector<TopologyEvent>& events) {
  PnmmState& z = m.pnmm;
  for (const auto& ev : events) {
    if (ev.kind == TopologyEvent::Kind::Convert) {
      for (Id e : ev.ids)
        if (e < 0 || e >= static_cast<Id>(z.adaptive.zone.size())) misfit("a converted element out of range");
      convert_elements(m, ev.ids, Eigen::VectorXd::Zero(m.n_dofs()), nullptr);
    } else {
      if (ev.modes.size() != ev.ids.size()) misfit("a fracture event without its modes");
      for (size_t i = 0; i < ev.ids.size(); ++i) {
        const Id l = ev.ids[i];
        if (l < 0 || l >= z.links.size() || !z.links.intact(l) || ev.modes[i] == pnmm::LinkState::Intact)
          misfit("a broken link out of range");
        z.links.state[l] = ev.modes[i];
      }
      apply_fracture(m, ev.ids);
      z.blocks_dirty = true;
    }
  }
  z.events = events;
}

void save_model_state(const Model& m, ArchiveWriter& out) {
  const PnmmState& z = m.pnmm;
  out.section("topology");
  out.put(static_cast<std::uint64_t>(z.events.size()));
  for (const auto& ev : z.events) out.put(ev.kind), out.put(ev.ids), out.put(ev.modes);
  out.section("model");
  out.put(m.n_dofs()), out.put(m.n_elements()), out.put(z.particles.size()), out.put(z.links.size());
  out.put(m.time);
  out.put(m.displacement), out.put(m.velocity), out.put(m.acceleration), out.put(m.locked_penalty_force);
  out.put(m.stress), out.put(m.element_D);
  out.put(m.excavation_hold.has_value());
  if (m.excavation_hold) {
    const auto& h = *m.excavation_hold;
    out.put(h.force), out.put(h.start), out.put(h.duration), out.put(h.line);
  }
  put_active(out, m.penalties), put_active(out, m.loads), put_active(out, m.viscous);
  out.section("pnmm");
  out.put(z.particles.block), out.put(z.stress), out.put(z.strain), out.put(z.strain_rate);
  out.put(z.links.state), out.put(z.links.failure_time);
  out.put(z.n_blocks), out.put(z.blocks_dirty), out.put(z.splits_elements), out.put(z.splits_covers);
  out.put(z.crack_reached_zone_boundary);
  out.put(z.wall_force);
  out.put(z.damped);
  const AdaptiveZones& a = z.adaptive;
  out.put(a.converted_at), out.put(a.crack_stopped);
  out.put(a.converted), out.put(a.events), out.put(a.particles_added), out.put(a.links_added);
  out.put(a.first_time), out.put(a.stiffness_energy_change), out.put(a.crack_stops);
}

void load_model_state(Model& m, ArchiveReader& in) {
  PnmmState& z = m.pnmm;
  if (!z.events.empty()) throw std::logic_error("load_model_state: the model has changed since its build");
  in.section("topology");
  std::vector<TopologyEvent> events(in.take<std::uint64_t>());
  for (auto& ev : events) in.get(ev.kind), in.get(ev.ids), in.get(ev.modes);
  replay_topology(m, events);
  in.section("model");
  const Id dofs = in.take<Id>(), elements = in.take<Id>(), particles = in.take<Id>(), links = in.take<Id>();
  if (dofs != m.n_dofs() || elements != m.n_elements() || particles != z.particles.size() || links != z.links.size())
    misfit(std::to_string(dofs) + " dofs, " + std::to_string(elements) + " elements, " + std::to_string(particles) +
           " particles and " + std::to_string(links) + " links stored; " + std::to_string(m.n_dofs()) + ", " +
           std::to_string(m.n_elements()) + ", " + std::to_string(z.particles.size()) + " and " +
           std::to_string(z.links.size()) + " made (was the deck or a -D value changed?)");
  in.get(m.time);
  const size_t n = static_cast<size_t>(dofs);
  get_sized(in, m.displacement, n, "the displacement");
  get_sized(in, m.velocity, n, "the velocity");
  get_sized(in, m.acceleration, n, "the acceleration");
  get_sized(in, m.locked_penalty_force, n, "the locked spring force");
  get_sized(in, m.stress, static_cast<size_t>(elements), "the element stresses");
  get_sized(in, m.element_D, static_cast<size_t>(elements), "the element moduli");
  if (in.take<bool>()) {
    Model::ExcavationHold h;
    get_sized(in, h.force, n, "the excavation hold");
    in.get(h.start), in.get(h.duration), in.get(h.line);
    m.excavation_hold = std::move(h);
  } else {
    m.excavation_hold.reset();
  }
  get_active(in, m.penalties), get_active(in, m.loads), get_active(in, m.viscous);
  in.section("pnmm");
  const size_t np = static_cast<size_t>(particles), nl = static_cast<size_t>(links);
  get_sized(in, z.particles.block, np, "the particle blocks");
  get_sized(in, z.stress, np, "the particle stresses");
  get_sized(in, z.strain, np, "the particle strains");
  get_sized(in, z.strain_rate, np, "the particle strain rates");
  get_sized(in, z.links.state, nl, "the link states");
  get_sized(in, z.links.failure_time, nl, "the link failure times");
  in.get(z.n_blocks), in.get(z.blocks_dirty), in.get(z.splits_elements), in.get(z.splits_covers);
  in.get(z.crack_reached_zone_boundary);
  get_sized(in, z.wall_force, z.walls.size(), "the wall forces");
  get_sized(in, z.damped, z.damped.size(), "the fracture damping's elements");
  AdaptiveZones& a = z.adaptive;
  get_sized(in, a.converted_at, a.converted_at.size(), "the conversion times");
  in.get(a.crack_stopped);  // sized at the first crack stop
  if (a.crack_stopped.size() > static_cast<size_t>(elements)) misfit("the crack stops out of range");
  in.get(a.converted), in.get(a.events), in.get(a.particles_added), in.get(a.links_added);
  in.get(a.first_time), in.get(a.stiffness_energy_change), in.get(a.crack_stops);
}

}  // namespace nmmkit::coupling
