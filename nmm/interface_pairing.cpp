// pair_joint_faces (nmm/interface.hpp): matching the two faces of every joint curve.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "nmm/interface.hpp"

namespace nmmkit::nmm {

namespace {

constexpr double kAngleTol = 1e-8;      // rad: faces on one supporting line
constexpr double kRelativeTol = 1e-9;   // × bounding-box diagonal: offsets, overlaps
constexpr double kWeightTol = 1e-12;    // a cover weight difference counted as zero
constexpr double kPi = 3.14159265358979323846;

struct Face {
  Id element;
  Id curve;
  Vec2 a, b;
  double theta;  // direction of the canonical (x > 0, or x = 0 and y > 0) sense, (-π/2, π/2]
  // Filled per line cluster:
  int sense = 0;  // +1: a → b runs along the cluster's reference direction u
  double offset = 0, lo = 0, hi = 0;
};

double canonical_angle(const Vec2& d) {
  const bool forward = d.x() > 0 || (d.x() == 0 && d.y() > 0);
  const Vec2 c = forward ? d : Vec2(-d);
  return std::atan2(c.y(), c.x());
}

/// True when the jump u_B - u_A vanishes at x for every d: every global cover has the
/// same weight in A and in B there.
bool jump_vanishes_at(const geometry::CutResult& cut, Id ea, Id eb, const Vec2& x) {
  const auto& A = cut.elements[ea];
  const auto& B = cut.elements[eb];
  const auto wa = geometry::triangle_weights(cut.mesh, A.triangle, x);
  const auto wb = geometry::triangle_weights(cut.mesh, B.triangle, x);
  std::array<Id, 6> cover{A.covers[0], A.covers[1], A.covers[2], B.covers[0], B.covers[1], B.covers[2]};
  std::array<double, 6> coef{-wa[0], -wa[1], -wa[2], wb[0], wb[1], wb[2]};
  for (int i = 0; i < 6; ++i) {
    double sum = 0;
    bool first = true;  // the first occurrence of this cover sums all of them
    for (int j = 0; j < 6; ++j)
      if (cover[j] == cover[i]) {
        if (j < i) first = false;
        sum += coef[j];
      }
    if (first && std::abs(sum) > kWeightTol) return false;
  }
  return true;
}

/// Splits the index range `idx` (sorted by key) into runs whose consecutive keys differ
/// by at most tol; calls f(begin, end) for each run.
template <class Key, class F>
void for_each_chain(std::vector<std::size_t>& idx, std::size_t begin, std::size_t end, Key key,
                    double tol, F f) {
  std::size_t i = begin;
  while (i < end) {
    std::size_t j = i + 1;
    while (j < end && key(idx[j]) - key(idx[j - 1]) <= tol) ++j;
    f(i, j);
    i = j;
  }
}

}  // namespace

std::vector<InterfacePiece> pair_joint_faces(const geometry::CutResult& cut) {
  std::vector<InterfacePiece> pieces;
  BBox box;
  for (const auto& x : cut.mesh.nodes) box.add(x);
  const double scale = cut.mesh.nodes.empty() ? 1.0 : (box.max - box.min).norm();
  const double tol = kRelativeTol * (scale > 0 ? scale : 1.0);

  std::vector<Face> faces;
  for (Id e = 0; e < static_cast<Id>(cut.elements.size()); ++e)
    for (const auto& seg : cut.elements[e].joint_faces) {
      const Vec2 d = seg.b - seg.a;
      if (!(d.norm() > tol)) continue;
      faces.push_back({e, seg.curve, seg.a, seg.b, canonical_angle(d)});
    }
  if (faces.empty()) return pieces;

  std::vector<std::size_t> idx(faces.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) {
    const Face &f = faces[i], &g = faces[j];
    if (f.curve != g.curve) return f.curve < g.curve;
    if (f.theta != g.theta) return f.theta < g.theta;
    return i < j;
  });

  std::vector<std::size_t> line;      // indices of one angle cluster (scratch)
  std::vector<std::size_t> active;    // sweep: faces whose interval is still open

  // Pairs the faces of one supporting line: sort by start along u, sweep.
  auto sweep_line = [&](std::size_t* first, std::size_t* last, const Vec2& u) {
    std::sort(first, last, [&](std::size_t i, std::size_t j) {
      if (faces[i].lo != faces[j].lo) return faces[i].lo < faces[j].lo;
      return i < j;
    });
    active.clear();
    for (std::size_t* it = first; it != last; ++it) {
      const Face& f = faces[*it];
      active.erase(std::remove_if(active.begin(), active.end(),
                                  [&](std::size_t k) { return faces[k].hi <= f.lo + tol; }),
                   active.end());
      for (std::size_t k : active) {
        const Face& g = faces[k];
        if (g.sense == f.sense || g.element == f.element) continue;
        const double t0 = std::max(f.lo, g.lo), t1 = std::min(f.hi, g.hi);
        if (!(t1 - t0 > tol)) continue;
        const Face& A = f.element < g.element ? f : g;
        const Face& B = f.element < g.element ? g : f;
        const double ta = u.dot(A.a), tb = u.dot(A.b);
        auto on_a = [&](double t) -> Vec2 {
          if (std::abs(t - ta) <= tol) return A.a;
          if (std::abs(t - tb) <= tol) return A.b;
          return A.a + (t - ta) / (tb - ta) * (A.b - A.a);
        };
        InterfacePiece piece;
        piece.element_a = A.element;
        piece.element_b = B.element;
        piece.p = on_a(A.sense > 0 ? t0 : t1);
        piece.q = on_a(A.sense > 0 ? t1 : t0);
        piece.curve = A.curve;
        if (jump_vanishes_at(cut, A.element, B.element, piece.p) &&
            jump_vanishes_at(cut, A.element, B.element, piece.q))
          continue;
        pieces.push_back(piece);
      }
      active.push_back(*it);
    }
  };

  // One angle cluster: reference direction, senses, offsets; then split by offset.
  auto process_direction = [&](std::vector<std::size_t>& cluster) {
    const double theta = faces[cluster.front()].theta;
    const Vec2 u(std::cos(theta), std::sin(theta));
    const Vec2 m(-u.y(), u.x());
    for (std::size_t k : cluster) {
      Face& f = faces[k];
      f.sense = (f.b - f.a).dot(u) > 0 ? 1 : -1;
      f.offset = m.dot(0.5 * (f.a + f.b));
      const double ta = u.dot(f.a), tb = u.dot(f.b);
      f.lo = std::min(ta, tb);
      f.hi = std::max(ta, tb);
    }
    std::sort(cluster.begin(), cluster.end(), [&](std::size_t i, std::size_t j) {
      if (faces[i].offset != faces[j].offset) return faces[i].offset < faces[j].offset;
      return i < j;
    });
    for_each_chain(
        cluster, 0, cluster.size(), [&](std::size_t k) { return faces[k].offset; }, tol,
        [&](std::size_t b, std::size_t e) {
          if (e - b >= 2) sweep_line(cluster.data() + b, cluster.data() + e, u);
        });
  };

  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j < idx.size() && faces[idx[j]].curve == faces[idx[i]].curve) ++j;
    // Angle clusters of this curve.
    std::vector<std::pair<std::size_t, std::size_t>> clusters;
    for_each_chain(
        idx, i, j, [&](std::size_t k) { return faces[k].theta; }, kAngleTol,
        [&](std::size_t b, std::size_t e) { clusters.emplace_back(b, e); });
    // Directions near ±π/2 are the same line family: the first cluster joins the last.
    bool wrap = clusters.size() >= 2 &&
                faces[idx[clusters.front().first]].theta + kPi -
                        faces[idx[clusters.back().second - 1]].theta <=
                    kAngleTol;
    for (std::size_t c = wrap ? 1 : 0; c < clusters.size(); ++c) {
      line.assign(idx.begin() + static_cast<std::ptrdiff_t>(clusters[c].first),
                  idx.begin() + static_cast<std::ptrdiff_t>(clusters[c].second));
      if (wrap && c + 1 == clusters.size())
        line.insert(line.end(), idx.begin() + static_cast<std::ptrdiff_t>(clusters.front().first),
                    idx.begin() + static_cast<std::ptrdiff_t>(clusters.front().second));
      process_direction(line);
    }
    i = j;
  }
  return pieces;
}

}  // namespace nmmkit::nmm
