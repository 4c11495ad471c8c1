// PNMM per-step cost (issue 4), everything measured in the same run on one generated model
// per size: a W x H = 2 m x 1 m plane-strain block that is all PNMM (zone.method("pnmm",
// range.all(), {particle_size = h}), h chosen for the target particle count with
// particles ≈ area / (0.17 h²) (measured: the mesher's triangles average about 0.17 h²,
// not the equilateral 0.43 h²; the actual count is printed), cover size 3 h, bottom fixed
// in x and y, a traction of -3 MPa on the top, a rock too strong to break (tensile and
// cohesion 1e12 Pa). The phases of one step, each with the model's public functions:
//
// * link check: coupling::update_particles + coupling::fail_links on the stressed state
//   that one static stage left (nothing breaks: the time of the check itself);
// * contact search: pnmm::particle_contacts (one block: the cell-grid search of every
//   neighbour pair, none kept) + pnmm::wall_contacts for a wall 0.1 h under the block
//   (every bottom vertex is a candidate), margin 0.5 h as the stepper uses;
// * topology update: coupling::apply_fracture after k = 10, 100, 1000 links along
//   horizontal lines from the left edge (links.state = Tension), each k on a freshly
//   built model; the cost per broken link should not grow with the model size. Also
//   timed apart: pnmm::update_topology alone (on copies) and pnmm::relabel_blocks, the
//   union-find over all links that apply_fracture ends with (O(model) per call), and a
//   second event of k links (the right half) on the same model: the first event also
//   pays for the first growth of the model's element arrays (CoverSpace::add_element's
//   vector reallocation, O(elements); perf showed ~70% of a first call there);
// * assembly, analysis + factorisation (coupling::Stepper::prepare) and one bare solve
//   with the held factor (LinearSolver::solve_in_place; the least of several).
//
// * explicit step of a fragmenting model: the same block with the links that cross a
//   grid of lines 4 h apart broken (about a fifth of them, hundreds of blocks; rock too
//   strong for more to break), the traction applied at t = 0, 20 grid steps of the
//   explicit scheme with the library's defaults (dt auto, fracture damping, contact
//   caps); the step loop's time (link checks, contacts found and their forces, cracks,
//   elements) per particle per sub-step, with 1 and with 2 threads, each on a model
//   built afresh. Targets: ≤ 150 ns per particle per step on 2 threads at 1M particles,
//   flat within 1.5x across the sizes.
//
// Link check and contact search take the least time over repeated calls (at least 3,
// until 0.3 s). The last lines print the ratios: max/min over the sizes of the link check
// and contact search cost per particle (target: within 1.5x) and, for each k, the
// topology cost per broken link at the largest size over that at the smallest.
//
//   build-bench/bench/pnmm_step                          # 10k, 100k and 1M particles
//   build-bench/bench/pnmm_step --particles 10000,100000 # chosen sizes
//   build-bench/bench/pnmm_step --small                  # about 2k particles (smoke test)
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/clock.hpp"
#include "common/parallel.hpp"
#include "coupling/fracture.hpp"
#include "coupling/model.hpp"
#include "coupling/stepper.hpp"
#include "io/deck.hpp"
#include "pnmm/contact.hpp"

namespace {

using namespace nmmkit;

constexpr double kWidth = 2.0, kHeight = 1.0;
constexpr double kCoverFactor = 3.0;       // cover size / particle size
constexpr double kParticlesPerArea = 0.17;  // particles ≈ area / (0.17 h²), measured (see the header)
const std::vector<int> kBroken = {10, 100, 1000};

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

/// Least time of f over at least 3 calls, repeating until `budget` seconds have passed.
template <class F>
double least_seconds(F&& f, double budget = 0.3) {
  double best = 1e300, total = 0;
  for (int i = 0; i < 3 || total < budget; ++i) {
    const auto t0 = Clock::now();
    f();
    const double s = seconds_since(t0);
    best = std::min(best, s);
    total += s;
    if (i >= 1000) break;
  }
  return best;
}

/// Writes the deck for particle size h to a temporary file and returns its path.
std::string write_deck(double h) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("nmmkit_pnmm_step_" + std::to_string(getpid()) + ".lua"))
                               .string();
  char text[2048];
  std::snprintf(text, sizeof text,
                "-- bench/pnmm_step: an all-PNMM block, fixed bottom, traction on top (generated)\n"
                "model.new{ title = \"pnmm step bench\", plane = \"strain\" }\n"
                "geom.domain{ polygon = {{0, 0}, {%.17g, 0}, {%.17g, %.17g}, {0, %.17g}},\n"
                "             edges = {\"bottom\", \"right\", \"top\", \"left\"} }\n"
                "cover.mesh{ size = %.17g }\n"
                "material.define(\"rock\", { E = 30e9, nu = 0.25, rho = 2600, tensile = 1e12, cohesion = 1e12,\n"
                "                          friction = 40 })\n"
                "material.assign(range.all(), \"rock\")\n"
                "zone.method(\"pnmm\", range.all(), { particle_size = %.17g })\n"
                "bc.fix(range.boundary(\"bottom\"), \"xy\")\n"
                "bc.traction(range.boundary(\"top\"), { 0, -3e6 })\n"
                "model.solve{ static = true }\n",
                kWidth, kWidth, kHeight, kHeight, kCoverFactor * h, h);
  std::ofstream(path) << text;
  return path;
}

/// k intact links crossing horizontal lines y_j = H (j + 1) / (n + 1), line after line;
/// n is the fewest lines that hold k links. side 0: from the left edge rightwards over
/// x < 0.45 W (facet midpoint); side 1: from the right edge leftwards over x > 0.55 W.
std::vector<Id> links_along_lines(const coupling::Model& m, int k, int side) {
  const auto& P = m.pnmm.particles;
  const auto& L = m.pnmm.links;
  for (int lines = 1;; ++lines) {
    std::vector<Id> out;
    for (int j = 0; j < lines && static_cast<int>(out.size()) < k; ++j) {
      const double y0 = kHeight * (j + 1) / (lines + 1);
      std::vector<std::pair<double, Id>> on;
      for (Id l = 0; l < L.size(); ++l) {
        const double ya = P.centroid[L.a[l]].y(), yb = P.centroid[L.b[l]].y();
        const double xm = 0.5 * (L.p[l].x() + L.q[l].x());
        const bool in = side == 0 ? xm < 0.45 * kWidth : xm > 0.55 * kWidth;
        if ((ya - y0) * (yb - y0) < 0 && in && L.intact(l)) on.emplace_back(side == 0 ? xm : -xm, l);
      }
      std::sort(on.begin(), on.end());
      for (const auto& [x, l] : on) {
        if (static_cast<int>(out.size()) >= k) break;
        out.push_back(l);
      }
    }
    if (static_cast<int>(out.size()) >= k || lines > 400) {
      std::sort(out.begin(), out.end());
      return out;
    }
  }
}

struct Row {
  long target = 0;
  long particles = 0, links = 0, dofs = 0, elements = 0;
  double h = 0, build_s = 0, setup_s = 0, static_s = 0;
  double update_ms = 0, fail_ms = 0;       // link check parts
  double pairs_ms = 0, walls_ms = 0;       // contact search parts
  long pairs = 0, wall_points = 0;
  double assemble_ms = 0, analyse_ms = 0, factorize_ms = 0, solve_ms = 0;
  std::vector<double> topo_us_per_link;    // per kBroken: apply_fracture
  std::vector<double> topo_core_us_per_link;  // pnmm::update_topology alone
  std::vector<double> topo_ms;             // apply_fracture, the whole call
  std::vector<double> topo2_us_per_link;   // a second event on the same model
  double relabel_ms = 1e300;               // pnmm::relabel_blocks (in apply_fracture, O(model))
  std::vector<long> topo_links, topo_elements, topo_covers, topo_interfaces;
  double rebuild_s = 0, peak_mib = 0;

  double check_ms() const { return update_ms + fail_ms; }
  double contact_ms() const { return pairs_ms + walls_ms; }
  double per_particle_ns(double ms) const { return 1e6 * ms / static_cast<double>(particles); }
};

Row measure(long target) {
  Row r;
  r.target = target;
  r.h = std::sqrt(kWidth * kHeight / (kParticlesPerArea * static_cast<double>(target)));
  const std::string path = write_deck(r.h);
  auto scene = std::make_unique<coupling::Scene>(io::load_deck(path, {}, {}));
  std::filesystem::remove(path);

  auto t0 = Clock::now();
  auto model = coupling::build_model(*scene, {});
  r.build_s = seconds_since(t0);
  coupling::Model& m = *model;
  auto& z = m.pnmm;
  r.particles = z.particles.size();
  r.links = z.links.size();
  r.dofs = m.n_dofs();
  r.elements = m.n_elements();

  // Assembly and factorisation: the stepper's setup, then prepare().
  t0 = Clock::now();
  coupling::Stepper stepper(m, {});
  r.setup_s = seconds_since(t0);
  stepper.prepare();
  r.assemble_ms = 1e3 * stepper.assemble_seconds();
  r.analyse_ms = 1e3 * stepper.solver_stats().analyse_s;
  r.factorize_ms = 1e3 * stepper.solver_stats().factorize_s;

  // A stressed state: one static stage (reuses the factor).
  t0 = Clock::now();
  stepper.static_stage();
  r.static_s = seconds_since(t0);
  if (z.links.count(pnmm::LinkState::Intact) != z.links.size())
    throw std::runtime_error("pnmm_step: a link broke in the static stage");

  // Bare solve with the held factor; a fresh right-hand side each time.
  {
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(m.n_dofs());
    Eigen::VectorXd b = rhs;
    r.solve_ms = 1e3 * least_seconds([&] {
                   b = rhs;
                   stepper.solver().solve_in_place(b);
                 });
  }

  // Link check on the stressed state (dt of a dynamic step, so the rates are computed).
  Eigen::VectorXd d;
  stepper.total_displacement(d);
  const double dt = 1e-5;
  r.update_ms = 1e3 * least_seconds([&] { coupling::update_particles(m, d, dt); });
  long failed = 0;
  r.fail_ms = 1e3 * least_seconds([&] { failed += static_cast<long>(coupling::fail_links(m, m.time).size()); });
  if (failed != 0) throw std::runtime_error("pnmm_step: links failed during the link check");

  // Contact search with a wall under the block.
  const double margin = 0.5 * z.particle_size, thick = scene->thickness;
  std::vector<pnmm::WallLine> walls(1);
  walls[0].point = Vec2(0, -0.1 * r.h);
  walls[0].normal = Vec2(0, 1);
  r.pairs_ms = 1e3 * least_seconds([&] {
                 r.pairs = static_cast<long>(
                     pnmm::particle_contacts(*m.space, z.particles, z.links, d, margin, thick).size());
               });
  r.walls_ms = 1e3 * least_seconds([&] {
                 r.wall_points = static_cast<long>(
                     pnmm::wall_contacts(*m.space, z.particles, z.links, walls, d, m.time, margin, thick).size());
               });
  r.peak_mib = peak_rss_mib();

  // Topology update after k broken links, each k on a freshly built model.
  model.reset();
  for (int k : kBroken) {
    t0 = Clock::now();
    auto fresh = coupling::build_model(*scene, {});
    r.rebuild_s += seconds_since(t0);
    const std::vector<Id> broken = links_along_lines(*fresh, k, 0);
    for (Id l : broken) fresh->pnmm.links.state[l] = pnmm::LinkState::Tension;
    // Its parts: pnmm::update_topology alone (on copies, least of 3) ...
    double core = 1e300;
    for (int rep = 0; rep < 3; ++rep) {
      pnmm::Topology topo = fresh->pnmm.topology;
      pnmm::Particles particles = fresh->pnmm.particles;
      t0 = Clock::now();
      (void)pnmm::update_topology(topo, particles, fresh->pnmm.links, broken);
      core = std::min(core, seconds_since(t0));
    }
    t0 = Clock::now();
    const coupling::FractureChange change = coupling::apply_fracture(*fresh, broken);
    const double s = seconds_since(t0);
    // ... and the block relabelling it ends with (idempotent now: least of several).
    const double relabel =
        least_seconds([&] { (void)pnmm::relabel_blocks(fresh->pnmm.particles, fresh->pnmm.links); }, 0.05);
    r.topo_core_us_per_link.push_back(1e6 * core / static_cast<double>(std::max<size_t>(broken.size(), 1)));
    r.relabel_ms = std::min(r.relabel_ms, 1e3 * relabel);
    r.topo_ms.push_back(1e3 * s);
    // A second event of k links on the same model (the right half): the first one paid
    // for growing the model's element and cover arrays, which later events share.
    const std::vector<Id> again = links_along_lines(*fresh, k, 1);
    for (Id l : again) fresh->pnmm.links.state[l] = pnmm::LinkState::Tension;
    t0 = Clock::now();
    (void)coupling::apply_fracture(*fresh, again);
    r.topo2_us_per_link.push_back(1e6 * seconds_since(t0) / static_cast<double>(std::max<size_t>(again.size(), 1)));
    r.topo_links.push_back(static_cast<long>(broken.size()));
    r.topo_us_per_link.push_back(1e6 * s / static_cast<double>(std::max<size_t>(broken.size(), 1)));
    r.topo_elements.push_back(change.new_elements);
    r.topo_covers.push_back(static_cast<long>(change.new_covers.size()));
    r.topo_interfaces.push_back(change.new_interfaces);
    r.peak_mib = std::max(r.peak_mib, peak_rss_mib());
  }
  return r;
}

/// The links whose particle centres lie on either side of a line x = k s or y = k s.
std::vector<Id> links_on_grid(const coupling::Model& m, double s) {
  const auto& P = m.pnmm.particles;
  const auto& L = m.pnmm.links;
  std::vector<Id> out;
  auto cell = [&](double v) { return std::floor(v / s); };
  for (Id l = 0; l < L.size(); ++l) {
    const Vec2 &a = P.centroid[L.a[l]], &b = P.centroid[L.b[l]];
    if (cell(a.x()) != cell(b.x()) || cell(a.y()) != cell(b.y())) out.push_back(l);
  }
  return out;
}

struct ExplicitRow {
  long particles = 0, links = 0, broken = 0, blocks = 0, contacts = 0, substeps = 0;
  std::vector<int> threads;
  std::vector<double> ns_per_particle;  // the step loop per particle per sub-step, per thread count
  std::vector<double> loop_s;
};

ExplicitRow measure_explicit(long target, const std::vector<int>& threads) {
  ExplicitRow r;
  const double h = std::sqrt(kWidth * kHeight / (kParticlesPerArea * static_cast<double>(target)));
  const std::string path = write_deck(h);
  auto scene = std::make_unique<coupling::Scene>(io::load_deck(path, {}, {}));
  std::filesystem::remove(path);
  const int all = max_threads();
  for (int n : threads) {
    set_threads(n);
    auto model = coupling::build_model(*scene, {});
    coupling::Model& m = *model;
    const std::vector<Id> broken = links_on_grid(m, 4 * h);
    for (Id l : broken) m.pnmm.links.state[l] = pnmm::LinkState::Tension;
    (void)coupling::apply_fracture(m, broken);
    coupling::Stepper stepper(m, {});
    coupling::Stage stage;
    stage.kind = coupling::Stage::Kind::Dynamic;
    stage.scheme = "explicit";
    stage.dt_auto = true;
    stage.time = 20 * 0.9 * stepper.critical_time_step(0, stage.max_added_mass).dt;
    const coupling::StageReport rep = stepper.dynamic_stage(stage);
    const double loop = rep.update_s + rep.rhs_s + rep.solve_s;
    r.particles = m.pnmm.particles.size();
    r.links = m.pnmm.links.size();
    r.broken = static_cast<long>(broken.size());
    r.blocks = m.pnmm.n_blocks;
    r.contacts = static_cast<long>(stepper.contacts().size());
    r.substeps = rep.explicit_substeps;
    r.threads.push_back(n);
    r.loop_s.push_back(loop);
    r.ns_per_particle.push_back(1e9 * loop / static_cast<double>(r.particles) / static_cast<double>(rep.explicit_substeps));
  }
  set_threads(all);
  return r;
}

std::vector<long> parse_sizes(const char* s) {
  std::vector<long> out;
  for (const char* p = s; *p;) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !(v >= 100)) throw std::invalid_argument(std::string("pnmm_step: bad size list: ") + s);
    out.push_back(static_cast<long>(v));
    p = *end == ',' ? end + 1 : end;
    if (*end && *end != ',') throw std::invalid_argument(std::string("pnmm_step: bad size list: ") + s);
  }
  return out;
}

void usage() {
  std::fprintf(stderr,
               "usage: pnmm_step [--small] [--particles N1,N2,...]\n"
               "  default sizes 10000,100000,1000000 particles; --small: 2000\n");
}

double spread(const std::vector<Row>& rows, double (*f)(const Row&)) {
  double lo = 1e300, hi = 0;
  for (const auto& r : rows) lo = std::min(lo, f(r)), hi = std::max(hi, f(r));
  return hi / lo;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> sizes = {10000, 100000, 1000000};
  try {
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--small") == 0) {
        sizes = {2000};
      } else if (std::strcmp(argv[i], "--particles") == 0 && i + 1 < argc) {
        sizes = parse_sizes(argv[++i]);
      } else {
        usage();
        return 2;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    usage();
    return 2;
  }

  std::printf("PNMM per-step cost: %g m x %g m block, all PNMM, cover size %g x particle size\n", kWidth, kHeight,
              kCoverFactor);
  std::printf("%9s %9s %8s %8s %9s %8s %9s %8s %8s %8s %8s %8s %9s %8s %8s %8s %7s %7s %7s\n", "particles", "links",
              "dofs", "h_m", "check_ms", "ns/part", "contct_ms", "ns/part", "pairs", "wallpts", "top10_us",
              "top100", "top1000", "asm_ms", "anl_ms", "fact_ms", "solv_ms", "build_s", "peakMiB");
  std::vector<Row> rows;
  try {
    for (long n : sizes) {
      const Row r = measure(n);
      std::printf("%9ld %9ld %8ld %8.5f %9.3f %8.1f %9.3f %8.1f %8ld %8ld %8.2f %8.2f %9.2f %8.1f %8.1f %8.1f %7.2f "
                  "%7.1f %7.0f\n",
                  r.particles, r.links, r.dofs, r.h, r.check_ms(), r.per_particle_ns(r.check_ms()), r.contact_ms(),
                  r.per_particle_ns(r.contact_ms()), r.pairs, r.wall_points, r.topo_us_per_link[0],
                  r.topo_us_per_link[1], r.topo_us_per_link[2], r.assemble_ms, r.analyse_ms, r.factorize_ms,
                  r.solve_ms, r.build_s, r.peak_mib);
      std::fflush(stdout);
      rows.push_back(r);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pnmm_step: %s\n", e.what());
    if (rows.empty()) return 1;
    std::fprintf(stderr, "pnmm_step: reporting the sizes measured so far\n");
  }

  std::printf("\nDetail (ms unless noted)\n");
  std::printf("%9s %9s %9s %9s %9s %9s %9s %9s %9s\n", "particles", "elements", "update", "fail", "pair_srch",
              "wall_srch", "setup_s", "static_s", "rebuild_s");
  for (const auto& r : rows)
    std::printf("%9ld %9ld %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %9.2f\n", r.particles, r.elements, r.update_ms,
                r.fail_ms, r.pairs_ms, r.walls_ms, r.setup_s, r.static_s, r.rebuild_s);
  std::printf("\nTopology update after k broken links: new elements / covers / crack interfaces; apply_fracture\n"
              "ms for the call and us per broken link; pnmm::update_topology alone, us per broken link\n");
  std::printf("%9s %6s %17s %9s %9s %9s %9s %11s %8s\n", "particles", "k", "elem/cov/ifc", "call_ms", "us/link",
              "2nd_us/l", "topo_us/l", "relabel_ms", "ns/part");
  for (const auto& r : rows)
    for (size_t i = 0; i < kBroken.size(); ++i)
      std::printf("%9ld %6ld %5ld/%5ld/%5ld %9.3f %9.2f %9.2f %9.2f %11.3f %8.1f\n", r.particles, r.topo_links[i],
                  r.topo_elements[i], r.topo_covers[i], r.topo_interfaces[i], r.topo_ms[i], r.topo_us_per_link[i],
                  r.topo2_us_per_link[i], r.topo_core_us_per_link[i], r.relabel_ms, r.per_particle_ns(r.relabel_ms));

  std::printf("\nExplicit step of a fragmenting model (links across a 4 h grid broken, 20 grid steps, library\n"
              "defaults): the step loop per particle per sub-step, 1 and 2 threads\n");
  std::printf("%9s %9s %8s %7s %9s %8s %10s %10s %8s\n", "particles", "broken", "broken%", "blocks", "contacts",
              "substeps", "ns/p_1thr", "ns/p_2thr", "speedup");
  std::vector<ExplicitRow> explicit_rows;
  try {
    for (long n : sizes) {
      const ExplicitRow r = measure_explicit(n, {1, 2});
      std::printf("%9ld %9ld %8.1f %7ld %9ld %8ld %10.1f %10.1f %8.2f\n", r.particles, r.broken,
                  100.0 * static_cast<double>(r.broken) / static_cast<double>(r.links), r.blocks, r.contacts,
                  r.substeps, r.ns_per_particle[0], r.ns_per_particle[1], r.ns_per_particle[0] / r.ns_per_particle[1]);
      std::fflush(stdout);
      explicit_rows.push_back(r);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pnmm_step: explicit: %s\n", e.what());
  }

  if (rows.size() > 1) {
    const Row &lo = rows.front(), &hi = rows.back();
    std::printf("\nRatios over the sizes (%ld .. %ld particles)\n", lo.particles, hi.particles);
    std::printf("link check ns/particle max/min:      %.2f (target <= 1.5)\n",
                spread(rows, [](const Row& r) { return r.per_particle_ns(r.check_ms()); }));
    std::printf("contact search ns/particle max/min:  %.2f (target <= 1.5)\n",
                spread(rows, [](const Row& r) { return r.per_particle_ns(r.contact_ms()); }));
    for (size_t i = 0; i < kBroken.size(); ++i) {
      double a = 1e300, b = 0;
      for (const auto& r : rows) a = std::min(a, r.topo_us_per_link[i]), b = std::max(b, r.topo_us_per_link[i]);
      std::printf("topology k=%-4d us/link, largest / smallest size: %.2f (max/min over the sizes %.2f); "
                  "2nd event %.2f; update_topology alone %.2f\n",
                  kBroken[i], hi.topo_us_per_link[i] / lo.topo_us_per_link[i], b / a,
                  hi.topo2_us_per_link[i] / lo.topo2_us_per_link[i],
                  hi.topo_core_us_per_link[i] / lo.topo_core_us_per_link[i]);
    }
  }
  if (explicit_rows.size() > 1) {
    double a = 1e300, b = 0;
    for (const auto& r : explicit_rows) a = std::min(a, r.ns_per_particle[1]), b = std::max(b, r.ns_per_particle[1]);
    std::printf("explicit step ns/particle (2 threads) max/min: %.2f (target <= 1.5); at %ld particles %.1f "
                "(target <= 150)\n",
                b / a, explicit_rows.back().particles, explicit_rows.back().ns_per_particle[1]);
  }
  return rows.size() == sizes.size() && explicit_rows.size() == sizes.size() ? 0 : 1;
}
