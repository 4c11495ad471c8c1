#include "coupling/model_size.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"

#include "coupling/groups.hpp"
#include "coupling/model.hpp"
#include "geometry/polygon.hpp"

namespace nmmkit::coupling {

namespace {

template <class Size, class Counts>
double estimate_count(const Polygon& outer, const Size& h, const Counts& counts, double per_cell,
                      double limit) {
  if (outer.size() < 3) return 0;
  Vec2 lo = outer[0], hi = outer[0];
  for (const auto& p : outer) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double side = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  if (!std::isfinite(side) || side <= 0) return 0;
  double total = 0;
  auto cell = [&](auto&& self, Vec2 corner, double w, int depth) -> void {
    if (total > limit) return;
    const Vec2 c = corner + Vec2(w / 2, w / 2);
    const double hc = h(c);
    if (!(hc > 0) || !std::isfinite(hc)) {
      total = std::numeric_limits<double>::infinity();
      return;
    }
    if (hc < w * std::sqrt(2.0) && depth < 40) {
      for (int k = 0; k < 4; ++k) self(self, corner + Vec2((k % 2) * w / 2, (k / 2) * w / 2), w / 2, depth + 1);
      return;
    }
    if (geometry::contains(outer, c) && counts(c)) total += per_cell * w * w / (std::sqrt(3.0) / 4 * hc * hc);
  };
  cell(cell, lo, side, 0);
  return total;
}

}  // namespace

ModelSizeEstimate estimate_model_size(const Scene& scene, double limit) {
  ModelSizeEstimate out;
  if (!(scene.cover.size > 0)) return out;  // the build refuses it
  const geometry::SizeField cover = cover_size_field(scene);
  out.triangles = estimate_count(scene.domain.outer, cover, [](const Vec2&) { return true; }, 3, limit);
  bool any_pnmm = false;
  for (const auto& z : scene.zone_methods) any_pnmm = any_pnmm || z.has_particles();
  if (!any_pnmm || out.triangles > limit) return out;
  // As coupling/pnmm_build.cpp's size field: the last zone holding the point, its particle
  // size, refined. An adaptive zone's particles are meshed at the build too.
  const GroupResolver groups(scene);
  auto zone_at = [&](const Vec2& x) -> const ZoneMethod* {
    const ZoneMethod* zone = nullptr;
    const auto in_group = groups.at(x);
    for (const auto& zm : scene.zone_methods)
      if (zm.range.kind() == Range::Kind::Area && zm.range.contains(x, in_group)) zone = &zm;
    return zone;
  };
  auto particle = [&](const Vec2& x) {
    double h = scene.cover.size;
    if (const auto* zone = zone_at(x); zone && zone->has_particles()) {
      h = zone->particle_size;
      for (const auto& r : zone->refine) h = std::min(h, r.size + 0.3 * r.range.distance(x));
    }
    return h;
  };
  auto in_pnmm = [&](const Vec2& x) {
    const auto* zone = zone_at(x);
    return zone && zone->has_particles();
  };
  out.particles = estimate_count(scene.domain.outer, particle, in_pnmm, 6, limit);
  return out;
}

void check_model_fits_memory(const Scene& scene) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;  // unknown: no check
  const double memory = static_cast<double>(pages) * static_cast<double>(page);  // bytes
  constexpr double kBytesPerPiece = 1024;  // a low estimate per triangle and per particle
  const ModelSizeEstimate e = estimate_model_size(scene, 2 * memory / kBytesPerPiece);
  const double need = kBytesPerPiece * (e.triangles + e.particles);
  if (!(need > memory)) return;
  int line = scene.cover.line;
  if (e.particles > e.triangles)
    for (const auto& z : scene.zone_methods)
      if (z.has_particles()) line = z.line;
  // The count stops once past the limit: "more than" what it reached.
  const std::string what = e.particles > e.triangles ? "the zone's particle_size" : "the cover.mesh size";
  throw InputError("this model would have more than " + fmt_g(e.triangles + e.particles) +
                       " cover triangles and particles, at least " + fmt_g(need / 1e9) +
                       " GB of memory, and this machine has " + fmt_g(memory / 1e9) +
                       " GB: it cannot be built. Make " + what +
                       " larger, or refine only where it is needed (refine = {...})",
                   line);
}

}  // namespace nmmkit::coupling
