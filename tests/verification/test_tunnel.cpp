// The tunnel rockburst example (examples/tunnel_rockburst): its in-situ stage against
// Kirsch, its coupled model against pure NMM, and a static stage whose fracture frees
// blocks refused with the cure.
//
// Kirsch (tension positive, far field Sx = −PH, Sy = −PV, θ from +x):
//   σθθ(r, θ) = (Sx+Sy)/2 (1 + a²/r²) − (Sx−Sy)/2 (1 + 3a⁴/r⁴) cos 2θ,
//   u_r(a, θ) = a/(4G) [(Sx+Sy) + (Sx−Sy)(3 − 4ν) cos 2θ]   (the excavation displacement).
// The wall values: at the sidewalls (θ = 0°, 180°) σθθ(a) = 3 Sy − Sx = PH − 3 PV (compression negative),
// at the crown σθθ(a) = 3 Sx − Sy = PV − 3 PH.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "pipeline.hpp"

namespace nmmkit::testing {
namespace {

constexpr double a = 1.0, E = 50e9, nu = 0.25;  // the deck's tunnel radius (m) and granite
constexpr double G = E / (2 * (1 + nu));

struct Case {
  const char* name;
  double PH, PV;  // Pa, compression positive
};
constexpr Case kCases[] = {{"a", 20e6, 10e6}, {"b", 10e6, 1e6}, {"c", 20e6, 2e6}};

double kirsch_hoop(const Case& c, double r, double theta) {
  const double Sx = -c.PH, Sy = -c.PV;
  return (Sx + Sy) / 2 * (1 + a * a / (r * r)) - (Sx - Sy) / 2 * (1 + 3 * std::pow(a / r, 4)) * std::cos(2 * theta);
}
double kirsch_wall_radial(const Case& c, double theta) {
  const double Sx = -c.PH, Sy = -c.PV;
  return a / (4 * G) * ((Sx + Sy) + (Sx - Sy) * (3 - 4 * nu) * std::cos(2 * theta));
}

double angle_between(double t, double t0) { return std::abs(std::remainder(t - t0, 2 * M_PI)); }

// The area-weighted mean hoop stress of the elements whose centroid lies in the wall
// window a <= r <= a + depth, |θ − θ0| <= half_angle, and the same mean of Kirsch at
// those centroids. Order-0 covers give each element a constant stress, so one element
// against the closed form at a point scatters by the stress gradient across it (±10 %
// at the wall, where σθθ changes by 3a⁴/r⁵ per m); the window's mean compares like
// with like and leaves the discretisation error.
struct WindowMean {
  double model = 0, kirsch = 0;
};
WindowMean wall_window(const Solved& s, const Case& c, double theta0, double depth, double half_angle) {
  const auto& m = *s.model;
  double area = 0;
  WindowMean w;
  for (Id e = 0; e < m.n_elements(); ++e) {
    const Vec2 x = m.element_centroid(e);
    const double r = x.norm(), t = std::atan2(x.y(), x.x());
    if (r < a || r > a + depth || angle_between(t, theta0) > half_angle) continue;
    const Eigen::Vector3d& sg = m.stress[e];
    const double ct = std::cos(t), st = std::sin(t);
    const double hoop = sg[0] * st * st + sg[1] * ct * ct - 2 * sg[2] * st * ct;
    const double A = m.space->area(e);
    w.model += A * hoop;
    w.kirsch += A * kirsch_hoop(c, r, t);
    area += A;
  }
  w.model /= area;
  w.kirsch /= area;
  return w;
}

// In-situ stage, the deck's default resolution (near-field covers 0.1 m, particles 0.05
// m, Weibull m = 10): the wall windows (0.3 m deep, ±10°) at both sidewalls and the
// crown within 3 % of the largest wall stress |PV − 3 PH| of the case (the issue's
// tolerance: the sidewall value alone is small in case b, 3PV − PH = −7 MPa, its window
// mean −3.6 MPa), and the wall's radial displacement within 3 %. The square model's
// boundary at L = 10 a adds about (a/L)² = 1 %.
TEST(Tunnel, InSituStageMatchesKirschForTheThreeCases) {
  for (const Case& c : kCases) {
    const Solved s = solve_deck(source_path("examples/tunnel_rockburst/deck.lua"), {{"case", c.name}, {"stages", "static"}});
    const double scale = std::abs(c.PV - 3 * c.PH);
    for (double theta : {0.0, M_PI, M_PI / 2, -M_PI / 2}) {
      const WindowMean w = wall_window(s, c, theta, 0.3, 10 * M_PI / 180);
      std::printf("tunnel case %s θ = %4.0f°: wall window hoop %.4g MPa vs Kirsch %.4g MPa (%.2f %% of %.3g MPa)\n",
                  c.name, theta * 180 / M_PI, w.model / 1e6, w.kirsch / 1e6, 100 * (w.model - w.kirsch) / scale,
                  scale / 1e6);
      EXPECT_NEAR(w.model, w.kirsch, 0.03 * scale) << "case " << c.name << " at θ = " << theta;
    }
  }
}

// The in-situ stage's wall displacement, from opposite points, (u(p) − u(−p)) · p̂ / 2:
// the deck holds the rigid-body motion at the left edge's middle, which shifts the whole
// model by the far field's displacement there; the difference cancels the shift. The
// displacement feels the boundary's distance as a/L (the stresses as (a/L)²): at the
// deck's L = 10 a the sidewall's u_r is 3.4 % above Kirsch in case c, at L = 20 a 0.5 %
// (measured). So this runs at L = 20 a (far-field covers 0.25 m: the static field is smooth
// there), within 3 % of the case's largest wall |u_r| (the crown's is small in case a,
// −0.125 mm against −0.625 mm at the sidewalls). Measured within 0.6 %.
TEST(Tunnel, InSituWallDisplacementMatchesKirsch) {
  for (const Case& c : kCases) {
    const Solved s = solve_deck(source_path("examples/tunnel_rockburst/deck.lua"),
                                {{"case", c.name}, {"stages", "static"}, {"L", "20"}, {"h", "0.25"}});
    const double scale = std::max(std::abs(kirsch_wall_radial(c, 0)), std::abs(kirsch_wall_radial(c, M_PI / 2)));
    for (double theta : {0.0, M_PI / 2}) {
      const Vec2 n(std::cos(theta), std::sin(theta)), off(-1e-3 * n.y(), 1e-3 * n.x());
      const Vec2 p = (a + 1e-3) * n + off;
      const double ur = 0.5 * (s.displacement_at(p) - s.displacement_at(-p)).dot(n);
      const double expected = kirsch_wall_radial(c, theta);
      std::printf("tunnel case %s θ = %4.0f°: wall u_r %.5g mm vs Kirsch %.5g mm (%.2f %% of %.4g mm)\n", c.name,
                  theta * 180 / M_PI, 1e3 * ur, 1e3 * expected, 100 * (ur - expected) / scale, 1e3 * scale);
      EXPECT_NEAR(ur, expected, 0.03 * scale) << "case " << c.name << " at θ = " << theta;
    }
  }
}

// The tunnel excavated from the pre-stressed rock (-D excavate=1: an in-situ stage
// without it, model.excavate, a static stage) equals the tunnel built with its hole
// (the in-situ stage is then its excavation): the PNMM ring's particles carried over
// from the rock they were part of. Without the Weibull draw (-D m=0) the element and
// particle stresses agree to 1e-10 of the largest (measured ~1e-15); with it they
// differ by design: the excavated rock keeps its own draw, a model built with the hole
// draws anew for its own particles (5–12 % at single wall points).
TEST(Tunnel, ExcavatedTunnelEqualsTheTunnelBuiltWithItsHole) {
  const std::map<std::string, std::string> base{{"size", "small"}, {"m", "0"}, {"h", "0.5"}, {"stages", "static"}};
  auto with = base;
  with["excavate"] = "1";
  const Solved ex = solve_deck(source_path("examples/tunnel_rockburst/deck.lua"), with);
  const Solved hole = solve_deck(source_path("examples/tunnel_rockburst/deck.lua"), base);
  ASSERT_EQ(ex.model->n_elements(), hole.model->n_elements());
  ASSERT_EQ(ex.model->pnmm.particles.size(), hole.model->pnmm.particles.size());
  double ds = 0, smax = 0;
  for (Id e = 0; e < ex.model->n_elements(); ++e) {
    ds = std::max(ds, (ex.model->stress[e] - hole.model->stress[e]).cwiseAbs().maxCoeff());
    smax = std::max(smax, hole.model->stress[e].cwiseAbs().maxCoeff());
  }
  double dp = 0;
  for (Id p = 0; p < ex.model->pnmm.particles.size(); ++p)
    dp = std::max(dp, (ex.model->pnmm.stress[p] - hole.model->pnmm.stress[p]).cwiseAbs().maxCoeff());
  std::printf("tunnel excavated vs built with the hole: element stress %.3g, particle stress %.3g of %.3g Pa\n", ds,
              dp, smax);
  EXPECT_LE(ds, 1e-10 * smax);
  EXPECT_LE(dp, 1e-10 * smax);
}

// Kirsch's Cartesian stress (Pa, tension positive) at (x, y): σrr, σθθ, σrθ of the hole
// under the far field Sx = −PH, Sy = −PV, rotated to x, y.
Eigen::Vector3d kirsch_xy(const Case& c, double x, double y) {
  const double Sx = -c.PH, Sy = -c.PV, r = std::hypot(x, y), t = std::atan2(y, x);
  const double q = a * a / (r * r), m = (Sx + Sy) / 2, d = (Sx - Sy) / 2;
  const double srr = m * (1 - q) + d * (1 - 4 * q + 3 * q * q) * std::cos(2 * t);
  const double stt = m * (1 + q) - d * (1 + 3 * q * q) * std::cos(2 * t);
  const double srt = -d * (1 + 2 * q - 3 * q * q) * std::sin(2 * t);
  const double ct = std::cos(t), st = std::sin(t);
  return {srr * ct * ct + stt * st * st - 2 * srt * st * ct, srr * st * st + stt * ct * ct + 2 * srt * st * ct,
          (srr - stt) * st * ct + srt * (ct * ct - st * st)};
}

// The deck's disc probes (history.add(..., { radius = 0.1 }) at r = 1.1 a: the mean of
// the particles in the rock 0 to 0.2 m from the wall; coupling/disc_probe.hpp) follow the
// field, not the mesh: at three particle sizes (0.1, 0.05, 0.025 m) the in-situ disc means
// agree with each other to 1 % of the largest wall stress |PV − 3 PH| (measured 0.5 %)
// and with Kirsch's mean over the same disc to 3 % (the in-situ test's tolerance;
// measured 1.8 % at the crown: the particles straddling the disc's edge). The point
// probes at r = 1.05 a read one particle each and spread by 2.8 MPa (5.6 %) at the crown.
TEST(Tunnel, DiscProbesFollowTheFieldNotTheMesh) {
  const Case& c = kCases[0];
  const double scale = std::abs(c.PV - 3 * c.PH);
  // Kirsch's mean over each disc (midpoint rule on a 400 × 400 grid, the rock part).
  struct Disc {
    const char* name;
    double x, y;
    int component;  // 0: σxx (the crown's hoop), 1: σyy (the sidewalls')
  };
  const Disc discs[] = {{"hoop_right_disc", 1.1, 0, 1}, {"hoop_left_disc", -1.1, 0, 1}, {"hoop_crown_disc", 0, 1.1, 0}};
  std::map<std::string, double> kirsch;
  for (const Disc& d : discs) {
    double sum = 0;
    long n = 0;
    for (int i = 0; i < 400; ++i)
      for (int j = 0; j < 400; ++j) {
        const double dx = -0.1 + 0.2 * (i + 0.5) / 400, dy = -0.1 + 0.2 * (j + 0.5) / 400;
        const double x = d.x + dx, y = d.y + dy;
        if (dx * dx + dy * dy > 0.01 || std::hypot(x, y) < a) continue;
        sum += kirsch_xy(c, x, y)[d.component];
        ++n;
      }
    kirsch[d.name] = sum / static_cast<double>(n);
  }
  std::map<std::string, std::vector<double>> disc, point;
  for (const char* size : {"small", "default", "fine"}) {
    const Solved s = solve_deck(source_path("examples/tunnel_rockburst/deck.lua"),
                                {{"case", c.name}, {"stages", "static"}, {"size", size}});
    for (const Disc& d : discs) {
      const double v = s.probe(d.name);
      std::printf("size %-7s %s %.4g MPa (Kirsch's disc mean %.4g MPa)\n", size, d.name, v / 1e6, kirsch[d.name] / 1e6);
      EXPECT_NEAR(v, kirsch[d.name], 0.03 * scale) << size << " " << d.name;
      disc[d.name].push_back(v);
    }
    point["hoop_crown"].push_back(s.probe("hoop_crown"));
  }
  for (const auto& [name, values] : disc) {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    EXPECT_LT(*hi - *lo, 0.01 * scale) << name << ": the disc means of three particle sizes";
  }
  const auto [lo, hi] = std::minmax_element(point["hoop_crown"].begin(), point["hoop_crown"].end());
  std::printf("point probe hoop_crown spread over the sizes: %.3g MPa\n", (*hi - *lo) / 1e6);
}

// With the Weibull draw the excavated rock keeps its particles' strengths, so each PNMM
// element's weakest strength (PnmmState::element_strength: what the fracture damping's
// onset and an adaptive trigger take the element's stress against) is that of the
// particles it carries, exactly, not that of the draw the new model's build made.
TEST(Tunnel, ExcavatedTunnelKeepsItsElementsWeakestStrengths) {
  const Solved ex = solve_deck(source_path("examples/tunnel_rockburst/deck.lua"),
                               {{"size", "small"}, {"h", "0.5"}, {"stages", "static"}, {"excavate", "1"}});
  const auto& z = ex.model->pnmm;
  long checked = 0;
  for (Id e = 0; e < ex.model->n_elements(); ++e) {
    const auto& ids = z.topology.element_particles[e];
    if (ex.model->element_method[e] != 1 || ids.empty()) continue;
    double tensile = 1e300, cohesion = 1e300;
    for (Id p : ids) tensile = std::min(tensile, z.strength[p].tensile), cohesion = std::min(cohesion, z.strength[p].cohesion);
    EXPECT_EQ(z.element_strength[e].tensile, tensile) << e;
    EXPECT_EQ(z.element_strength[e].cohesion, cohesion) << e;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// The same with the near field left to a zone.adaptive: the excavated model's waiting
// particles keep the draws of the rock they were part of (the pre-excavation model's, at
// the same place), and each waiting element's stiffness is their mean D̄ and its weakest
// strength their least, exactly (coupling/adaptive.hpp: the waiting model is the drawn
// model's elastic twin).
TEST(Tunnel, ExcavatedAdaptiveTunnelKeepsItsWaitingParticlesDraws) {
  std::map<std::pair<double, double>, std::pair<double, double>> before;  // centroid -> (E, tensile)
  const Solved ex = run_deck_stages(
      source_path("examples/tunnel_rockburst/deck.lua"),
      {{"size", "small"}, {"h", "0.5"}, {"stages", "static"}, {"excavate", "1"}, {"adaptive", "1"}}, false,
      [&](const Solved& s) {
        if (!before.empty()) return;  // the first static stage: the rock before the excavation
        const auto& A = s.model->pnmm.adaptive;
        for (Id r = 0; r < A.reserve.size(); ++r)
          before[{A.reserve.centroid[r].x(), A.reserve.centroid[r].y()}] = {A.E[r], A.strength[r].tensile};
      });
  const auto& A = ex.model->pnmm.adaptive;
  ASSERT_GT(before.size(), 100U) << "the model before the excavation was seen";
  ASSERT_GT(A.waiting.size(), 100U);
  long carried = 0;
  for (Id r = 0; r < A.reserve.size(); ++r) {
    const auto it = before.find({A.reserve.centroid[r].x(), A.reserve.centroid[r].y()});
    if (it == before.end()) continue;  // a particle the hole's edge remeshed
    EXPECT_EQ(A.E[r], it->second.first) << r;
    EXPECT_EQ(A.strength[r].tensile, it->second.second) << r;
    ++carried;
  }
  EXPECT_GT(carried, static_cast<long>(A.reserve.size()) / 2);
  for (Id e : A.waiting) {
    Eigen::Matrix3d DA = Eigen::Matrix3d::Zero();
    double area = 0, tensile = 1e300;
    for (Id r = A.reserve.begin(e); r < A.reserve.end(e); ++r)
      DA += A.D[r] * A.reserve.area[r], area += A.reserve.area[r], tensile = std::min(tensile, A.strength[r].tensile);
    EXPECT_EQ(ex.model->element_D[e], DA / area) << e;
    EXPECT_EQ(ex.model->pnmm.element_strength[e].tensile, tensile) << e;
  }
}

// A static stage whose fracture cascade frees blocks has no equilibrium: refused with
// what to do (run it dynamically or raise the strength), not "add bc.fix". Case c's
// sidewalls carry 14 MPa of hoop tension; links of 5 MPa break there.
TEST(Tunnel, StaticFractureThatFreesBlocksIsRefusedWithTheCure) {
  try {
    (void)solve_deck(source_path("examples/tunnel_rockburst/deck.lua"),
                     {{"case", "c"}, {"stages", "static"}, {"size", "small"}, {"tensile", "5e6"}});
    FAIL() << "the static stage should have been refused";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nothing holds"), std::string::npos) << what;
    EXPECT_NE(what.find("run the stage dynamically"), std::string::npos) << what;
  }
}

// Every stage of a deck, static and dynamic, with the histories at every step.
struct Histories {
  std::vector<double> time;
  std::map<std::string, std::vector<double>> h;
};
Histories run_all_stages(const std::map<std::string, std::string>& params) {
  Histories out;
  (void)run_deck_stages(source_path("examples/tunnel_rockburst/deck.lua"), params, true, [&](const Solved& s) {
    out.time.push_back(s.model->time);
    for (const auto& p : s.model->probes) out.h[p.name].push_back(s.stepper->probe(p));
  });
  return out;
}

// A homogeneous PNMM element is its NMM element (coupling/pnmm_state.hpp: the particle
// sums of K, M and f are exact), so a near field that cannot break (strengths 1e15 Pa,
// no Weibull draw, no fracture damping, which acts on PNMM elements only) must give the
// pure NMM model's histories on the same covers: the explicit dynamic stage through the
// pulse's arrival at the wall and its reflection (2.6 ms), to 1e-10 of each history's
// largest value (rounding of the particle sums, ~1e-15 relative, grows with the steps;
// measured 2e-14). dt = 5e-6 s is below both models' critical steps (7.0e-6 s, a cut
// cover at the wall), so both take the same steps.
TEST(Tunnel, UnbreakableCoupledNearFieldEqualsPureNmm) {
  std::map<std::string, std::string> params{{"size", "small"}, {"tensile", "1e15"}, {"cohesion", "1e15"},
                                            {"m", "0"}, {"fracture_damping", "0"}, {"time", "2.6e-3"}, {"dt", "5e-6"}};
  const Histories coupled = run_all_stages(params);
  params["pnmm"] = "0";
  const Histories nmm = run_all_stages(params);
  ASSERT_EQ(coupled.time.size(), nmm.time.size());
  for (const char* name : {"hoop_right", "hoop_left", "hoop_crown", "sxx_free", "vx_left_wall"}) {
    const auto& c = coupled.h.at(name);
    const auto& n = nmm.h.at(name);
    double scale = 0, diff = 0;
    for (size_t i = 0; i < c.size(); ++i) {
      scale = std::max(scale, std::abs(n[i]));
      diff = std::max(diff, std::abs(c[i] - n[i]));
    }
    std::printf("tunnel coupled vs NMM: %-12s largest %.4g, largest difference %.3g (%.2g relative)\n", name, scale,
                diff, diff / scale);
    EXPECT_LE(diff, 1e-10 * scale) << name;
  }
  EXPECT_EQ(coupled.h.at("broken").back(), 0);
}

// Coupled against full PNMM on the same covers (a small model: L = 5 m, 0.1 m particles
// on 0.2 m covers everywhere; the coupled near field is the ring r <= 2a, the full one
// the whole model), rock that breaks (no Weibull draw, so a PNMM element of either
// model is its NMM element). Until the first link breaks the two must agree to rounding:
// measured 6e-14 of each history's largest value (the in-situ states differ by 5e-14,
// the solver's rounding of two equal systems), bound 1e-10. The fracture damping comes
// on only where the stress reaches the strength (fracture_damping_trigger = 1), as no
// element of either model gets there before the first break. With the default trigger
// 0 it damps every PNMM element from the start, and the full model's far field then
// damps the pulse along its path: its wall velocity departs from the coupled model's by
// more than 1 % of its peak before the first break (measured 7.6 %). Both first breaks
// come at the same step (measured 1.116 ms).
TEST(Tunnel, CoupledEqualsFullPnmmOnTheSameCoversUntilTheFirstBreak) {
  std::map<std::string, std::string> params{{"size", "small"}, {"L", "5"},          {"h", "0.2"}, {"m", "0"},
                                            {"time", "1.25e-3"}, {"fracture_damping_trigger", "1"}};
  params["ring"] = "2";
  const Histories coupled = run_all_stages(params);
  params["ring"] = "7.2";  // beyond the corners: PNMM everywhere
  const Histories full = run_all_stages(params);
  params["fracture_damping_trigger"] = "0";
  const Histories full_damped = run_all_stages(params);
  ASSERT_EQ(coupled.time.size(), full.time.size());
  ASSERT_EQ(coupled.time.size(), full_damped.time.size());
  auto first_break = [](const Histories& r) {
    const auto& b = r.h.at("broken");
    return static_cast<size_t>(std::find_if(b.begin(), b.end(), [](double n) { return n > 0; }) - b.begin());
  };
  const size_t end = first_break(full);
  ASSERT_LT(end, full.time.size()) << "the pulse must break links before the stage ends";
  EXPECT_EQ(first_break(coupled), end);
  auto difference = [end](const Histories& x, const Histories& y, const char* name) {
    const auto& u = x.h.at(name);
    const auto& v = y.h.at(name);
    double scale = 0, diff = 0;
    for (size_t i = 0; i < end; ++i) {
      scale = std::max(scale, std::abs(v[i]));
      diff = std::max(diff, std::abs(u[i] - v[i]));
    }
    EXPECT_GT(scale, 0) << name;
    return diff / scale;
  };
  for (const char* name : {"hoop_right", "hoop_left", "hoop_crown", "sxx_free", "vx_left_wall", "Ek"}) {
    const double d = difference(coupled, full, name);
    std::printf("coupled vs full PNMM to the first break (%.4g ms): %-12s %.2g of its largest value\n",
                1e3 * full.time[end], name, d);
    EXPECT_LE(d, 1e-10) << name;
  }
  const double damped = difference(full_damped, coupled, "vx_left_wall");
  std::printf("full PNMM damped everywhere (trigger 0) vs coupled: wall velocity %.3g of its peak\n", damped);
  EXPECT_GT(damped, 1e-2);
}

// The pulse through the far field: the half sine of peak P0 = 50 MPa and T = 0.4 ms
// entered on the left viscous boundary (x = −10 m) reaches the free-field point (−4, −4)
// (off the tunnel's shadow; the wall's reflection comes back 1 ms after the peak) with
// its peak σxx − σxx,in-situ within 2 % of −P0, centred (half-amplitude crossings) at
// (x_e + 10 m) / c_p + T/2 within 1 % (the issue asks 2 % for both), x_e the centroid
// of the element the probe reads: an order-0 element's stress is constant, so it follows
// the pulse at its centroid. (The row of the extreme at the probe point moved from
// +0.5 % to +1.4 % with the mesh, as the 3 a ring's refinement remade it.) The default
// far field (covers 0.125 m, 15 per wavelength c_p T = 1.9 m) measured +0.3 % and
// +0.3 %; 0.25 m covers overshoot by 6.5 % (dispersion).
// Pure NMM (-D pnmm=0): the near field is not what is tested.
TEST(Tunnel, PulseArrivesInTheFreeFieldWithTheInputAmplitude) {
  Histories r;
  double x_probe = 0;  // the centroid of the element the probe reads (its stress is constant)
  (void)run_deck_stages(source_path("examples/tunnel_rockburst/deck.lua"), {{"pnmm", "0"}, {"time", "1.8e-3"}}, true,
                        [&](const Solved& sv) {
                          r.time.push_back(sv.model->time);
                          for (const auto& p : sv.model->probes) {
                            r.h[p.name].push_back(sv.stepper->probe(p));
                            if (p.name == "sxx_free") x_probe = sv.model->element_centroid(p.element).x();
                          }
                        });
  const auto& s = r.h.at("sxx_free");
  size_t peak = 0;
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] < s[peak]) peak = i;
  const double cp = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / 2650.0);
  const double amplitude = s[peak] - s.front(), expected_time = (x_probe + 10.0) / cp + 0.2e-3;
  // The pulse's time: the middle of its half-amplitude crossings (linear between rows).
  // Its top is flat to 0.1 % over ±2 rows, so the row of the extreme alone moves by
  // 10 µs (0.7 %) with the mesh.
  auto crossing = [&](size_t i, size_t j) {
    const double h = s.front() + amplitude / 2, f = (h - s[i]) / (s[j] - s[i]);
    return r.time[i] + f * (r.time[j] - r.time[i]);
  };
  size_t up = 0, down = peak;
  while (up + 1 < peak && !(s[up + 1] <= s.front() + amplitude / 2)) ++up;
  while (down + 1 < s.size() && s[down + 1] <= s.front() + amplitude / 2) ++down;
  ASSERT_LT(down + 1, s.size()) << "the pulse must have passed the probe";
  const double middle = 0.5 * (crossing(up, up + 1) + crossing(down, down + 1));
  std::printf("tunnel free field: pulse %.4g MPa (input -50), centred at %.4g ms (its extreme row %.4g ms; expected "
              "%.4g ms at x = %.4g m)\n",
              amplitude / 1e6, 1e3 * middle, 1e3 * r.time[peak], 1e3 * expected_time, x_probe);
  EXPECT_NEAR(amplitude, -50e6, 0.02 * 50e6);
  EXPECT_NEAR(middle, expected_time, 0.01 * expected_time);
}

}  // namespace
}  // namespace nmmkit::testing
