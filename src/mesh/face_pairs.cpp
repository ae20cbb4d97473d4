// The broad phase of the self-intersection test (mesh_internal.hpp): a bounding-volume
// hierarchy over the faces' boxes traversed against itself, and the fan certificate that lets
// the faces around a vertex pass without exact tests. No CGAL here: the exact tests of the
// pairs that remain are in mesh_cgal.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "grft/angles.hpp"
#include "mesh_internal.hpp"

namespace grft::mesh::detail {

namespace {

// A box in single precision, rounded outward, so that it holds the double box it stands for.
struct FBox {
  std::array<float, 3> lo, hi;
};

// x rounded to float, then moved out by more than one float spacing (|f| 2^-23, and 1e-37
// near zero), without branches: the rounding's direction is a coin toss per coordinate. A
// coordinate beyond float's range gives an infinite (still enclosing) bound.
float down(double x) {
  const float f = static_cast<float>(x), d = f - (std::abs(f) * 2.5e-7f + 1e-37f);
  return d == d ? d : -INFINITY;
}
float up(double x) {
  const float f = static_cast<float>(x), u = f + (std::abs(f) * 2.5e-7f + 1e-37f);
  return u == u ? u : INFINITY;
}

bool overlap(const FBox& a, const FBox& b) {
  // Closed boxes: touching counts (faces meeting at a point or an edge must be looked at).
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] && a.lo[2] <= b.hi[2] &&
         b.lo[2] <= a.hi[2];
}

void grow(FBox& a, const FBox& b) {
  for (int k = 0; k < 3; ++k) {
    a.lo[k] = std::min(a.lo[k], b.lo[k]);
    a.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
}

// The hierarchy: the faces in Morton order of their boxes' centres, leaves of kLeaf
// consecutive faces, and above them nodes joining two consecutive nodes of the level below.
constexpr int kLeaf = 4;

struct Node {
  FBox box;
  int begin, end;  // range of positions (faces in Morton order)
  int left = -1, right = -1;
  bool leaf() const { return left < 0; }
};

// Spreads the low 10 bits of x to every third bit.
std::uint32_t spread(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x30000ffu;
  x = (x | (x << 8)) & 0x300f00fu;
  x = (x | (x << 4)) & 0x30c30c3u;
  x = (x | (x << 2)) & 0x9249249u;
  return x;
}

// The positions' order (faces' indices into `boxes`) and the nodes; the root is the last node.
std::vector<Node> build(const std::vector<FBox>& boxes, std::vector<int>& order) {
  const std::size_t n = boxes.size();
  std::array<float, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const FBox& b : boxes)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], 0.5f * b.lo[k] + 0.5f * b.hi[k]);
      hi[k] = std::max(hi[k], 0.5f * b.lo[k] + 0.5f * b.hi[k]);
    }
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const float c = 0.5f * boxes[i].lo[k] + 0.5f * boxes[i].hi[k], span = hi[k] - lo[k];
      const float u = span > 0 && std::isfinite(span) ? (c - lo[k]) / span : 0.0f;
      const auto q = static_cast<std::uint32_t>(std::clamp(u, 0.0f, 1.0f) * 1023.0f);
      code |= spread(q) << k;
    }
    key[i] = (static_cast<std::uint64_t>(code) << 32) | i;
  }
  // Sorted by code, ties in face order (as std::sort of code << 32 | i would): an LSD radix
  // sort of the 30-bit codes in three stable passes of 10 bits (std::sort took 1.7 ms of the
  // 33k-triangle check here).
  {
    std::vector<std::uint64_t> tmp(n);
    for (int shift = 32; shift < 62; shift += 10) {
      std::array<std::size_t, 1025> count{};
      for (const std::uint64_t k : key) ++count[((k >> shift) & 1023u) + 1];
      for (std::size_t b = 0; b < 1024; ++b) count[b + 1] += count[b];
      for (const std::uint64_t k : key) tmp[count[(k >> shift) & 1023u]++] = k;
      key.swap(tmp);
    }
  }
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<int>(key[i] & 0xffffffffu);
  std::vector<Node> nodes;
  nodes.reserve(2 * (n / kLeaf + 1));
  // Leaves first (nodes 0 .. leaves - 1), then each level pairs the nodes of the one below; an
  // odd one out goes up as it is. The root is the last node.
  for (std::size_t b = 0; b < n; b += kLeaf) {
    Node nd{boxes[static_cast<std::size_t>(order[b])], static_cast<int>(b), static_cast<int>(std::min(n, b + kLeaf))};
    for (int i = nd.begin + 1; i < nd.end; ++i)
      grow(nd.box, boxes[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
    nodes.push_back(nd);
  }
  std::vector<int> level(nodes.size()), up;
  std::iota(level.begin(), level.end(), 0);
  while (level.size() > 1) {
    up.clear();
    for (std::size_t i = 0; i + 1 < level.size(); i += 2) {
      const Node &l = nodes[static_cast<std::size_t>(level[i])], &r = nodes[static_cast<std::size_t>(level[i + 1])];
      Node nd{l.box, l.begin, r.end, level[i], level[i + 1]};
      grow(nd.box, r.box);
      up.push_back(static_cast<int>(nodes.size()));
      nodes.push_back(nd);
    }
    if (level.size() % 2 == 1) up.push_back(level.back());
    level.swap(up);
  }
  return nodes;
}

// Faces with no corner in common that a separating axis keeps apart do not meet: the axes of
// the separating axis theorem for two triangles (their normals, and each edge of one crossed
// with each edge of the other), in double precision. Any direction is a valid axis, exact or
// not; what must be safe is each projection interval, so the gap must exceed a margin far
// above the rounding of the projections (about 4 epsilon |axis| |x - o|, o a corner of one).
constexpr double kAxisMargin = 1e-12;

bool separated(const TriMesh& m, const std::array<int, 3>& s, const std::array<int, 3>& t) {
  const Eigen::Vector3d o = m.vertices[static_cast<std::size_t>(s[0])];
  const Eigen::Vector3d p[3] = {Eigen::Vector3d::Zero(), m.vertices[static_cast<std::size_t>(s[1])] - o,
                                m.vertices[static_cast<std::size_t>(s[2])] - o};
  const Eigen::Vector3d q[3] = {m.vertices[static_cast<std::size_t>(t[0])] - o,
                                m.vertices[static_cast<std::size_t>(t[1])] - o,
                                m.vertices[static_cast<std::size_t>(t[2])] - o};
  // Lengths as 1-norms (no square roots; they bound the 2-norms, so the margin only grows).
  double reach = 0;
  for (int i = 0; i < 3; ++i) reach = std::max({reach, p[i].lpNorm<1>(), q[i].lpNorm<1>()});
  const auto apart = [&](const Eigen::Vector3d& axis) {
    double plo = INFINITY, phi = -INFINITY, qlo = INFINITY, qhi = -INFINITY;
    for (int i = 0; i < 3; ++i) {
      const double x = axis.dot(p[i]), y = axis.dot(q[i]);
      plo = std::min(plo, x);
      phi = std::max(phi, x);
      qlo = std::min(qlo, y);
      qhi = std::max(qhi, y);
    }
    const double margin = kAxisMargin * axis.lpNorm<1>() * reach;
    return phi + margin < qlo || qhi + margin < plo;
  };
  const Eigen::Vector3d ep[3] = {p[1] - p[0], p[2] - p[1], p[0] - p[2]},
                        eq[3] = {q[1] - q[0], q[2] - q[1], q[0] - q[2]};
  if (apart(ep[0].cross(ep[1])) || apart(eq[0].cross(eq[1]))) return true;
  for (const auto& a : ep)
    for (const auto& b : eq)
      if (apart(a.cross(b))) return true;
  return false;
}

// Whether the rays from c to the chain's vertices, projected along `normal`, make sectors that
// all turn counterclockwise, clearly (margins above the projection's rounding), and together
// cover the plane once (a cycle: the last ray is the first) or less than once (a path).
bool covers_once(const TriMesh& m, const Eigen::Vector3d& c, const std::vector<int>& chain, bool cycle,
                 Eigen::Vector3d normal) {
  const double nn = normal.norm();
  if (!(nn > 0) || !std::isfinite(nn)) return false;
  normal /= nn;
  const Eigen::Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
  double turn = 0;    // a path's turn
  int crossings = 0;  // a cycle's: sectors crossing the ray along e1 (its winding number)
  Eigen::Vector2d p0;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const Eigen::Vector3d r = m.vertices[static_cast<std::size_t>(chain[i])] - c;
    const Eigen::Vector2d p(r.dot(e1), r.dot(e2));
    // A ray close to the projection direction has a direction too uncertain to decide on.
    // (Squared lengths: |p| > 1e-6 |r|, and the sine of each sector above 1e-9.)
    if (!(p.squaredNorm() > 1e-12 * r.squaredNorm())) return false;
    if (i > 0) {
      const double s = p0.x() * p.y() - p0.y() * p.x();
      if (!(s > 0 && s * s > 1e-18 * p0.squaredNorm() * p.squaredNorm())) return false;
      if (cycle) crossings += p0.y() < 0 && p.y() >= 0;
      else turn += std::atan2(s, p0.dot(p));
    }
    p0 = p;
  }
  // Each sector turns by less than pi counterclockwise, so a cycle winds once if exactly one
  // sector passes from below the e1 axis to on or above it (the margins make the count that
  // of the exact projection). A path must turn less than once by more than its rounding
  // (each angle is within about 1e-9 rad).
  return cycle ? crossings == 1 : turn < 2 * kPi - 1e-3;
}

}  // namespace

std::vector<char> fan_vertices(const TriMesh& m, const std::vector<int>& faces) {
  const std::size_t nv = m.vertices.size();
  // Faces around each vertex (among `faces`), compressed rows.
  std::vector<int> start(nv + 1, 0);
  for (int f : faces)
    for (int v : m.faces[static_cast<std::size_t>(f)]) ++start[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> around(static_cast<std::size_t>(start[nv]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int f : faces)
      for (int v : m.faces[static_cast<std::size_t>(f)])
        around[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = f;
  }
  std::vector<char> ok(nv, 0);
  // Per vertex: each face is a rim edge {a, b} (its two other corners). The fan passes if the
  // rim edges form one simple path or cycle whose sectors, projected along the fan's mean
  // normal, all turn the same way and together turn once (cycle) or less than once (path).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
  std::vector<std::pair<int, int>> ends;  // (rim vertex, face slot), sorted
  std::vector<std::array<int, 2>> rim;    // per face slot: its two rim vertices
  std::vector<std::array<int, 2>> nb;     // per face slot: the slots it shares a rim vertex with
  std::vector<int> chain;                 // rim vertices in walk order
  for (std::size_t w = range.begin(); w < range.end(); ++w) {
    const int b = start[w], e = start[w + 1], d = e - b;
    if (d == 0 || d > 100000) continue;  // (the angle sum's rounding is bounded for d <= 1e5)
    rim.clear();
    ends.clear();
    for (int k = 0; k < d; ++k) {
      const auto& t = m.faces[static_cast<std::size_t>(around[static_cast<std::size_t>(b + k)])];
      std::array<int, 2> r{};
      int j = 0;
      for (int v : t)
        if (v != static_cast<int>(w) && j < 2) r[static_cast<std::size_t>(j++)] = v;
      rim.push_back(r);
      ends.emplace_back(r[0], k);
      ends.emplace_back(r[1], k);
    }
    std::sort(ends.begin(), ends.end());
    // Each rim vertex ends one or two faces; the faces it joins are neighbours in the fan.
    nb.assign(static_cast<std::size_t>(d), {-1, -1});  // neighbour slots (-1: none)
    bool simple = true;
    int open_ends = 0, start_slot = 0;
    for (std::size_t i = 0; i < ends.size() && simple;) {
      std::size_t j = i;
      while (j < ends.size() && ends[j].first == ends[i].first) ++j;
      if (j - i > 2) simple = false;
      else if (j - i == 1) {
        ++open_ends;
        start_slot = ends[i].second;
      } else {
        const int p = ends[i].second, q = ends[i + 1].second;
        if (p == q) simple = false;  // (a face with its rim twice: not a triangle)
        auto put = [&](int s, int o) {
          auto& x = nb[static_cast<std::size_t>(s)];
          if (x[0] < 0) x[0] = o;
          else x[1] = o;
        };
        put(p, q);
        put(q, p);
      }
      i = j;
    }
    if (!simple || (open_ends != 0 && open_ends != 2)) continue;
    // Walk: rays to the rim vertices in order.
    chain.clear();
    int prev = -1, cur = start_slot, entry = -1;
    if (open_ends == 2) {
      // start at the face with a free end: enter through that end
      const auto& r = rim[static_cast<std::size_t>(cur)];
      const bool free0 = std::count_if(ends.begin(), ends.end(), [&](const auto& x) { return x.first == r[0]; }) == 1;
      entry = free0 ? r[0] : r[1];
    } else {
      entry = rim[static_cast<std::size_t>(cur)][0];
    }
    int visited = 0;
    chain.push_back(entry);
    while (cur >= 0 && visited <= d) {
      const auto& r = rim[static_cast<std::size_t>(cur)];
      const int out = r[0] == entry ? r[1] : r[0];
      chain.push_back(out);
      ++visited;
      const auto& x = nb[static_cast<std::size_t>(cur)];
      int next = -1;
      for (int s : x)
        if (s >= 0 && s != prev) {
          const auto& rs = rim[static_cast<std::size_t>(s)];
          if (rs[0] == out || rs[1] == out) next = s;
        }
      if (next == start_slot && open_ends == 0) break;
      prev = cur;
      cur = next;
      entry = out;
    }
    if (visited != d) continue;  // several fans meet at w (a non-manifold vertex), or a cycle of the wrong length
    // chain: d + 1 rays; for a cycle the last is the first again. The projection: along the
    // faces' summed normals (area-weighted) first; where that fails, as at a crease between a
    // large face and small ones, along the angle-weighted normal (each face's unit normal
    // times its angle at w), which sees every face of a convex corner from in front.
    const Eigen::Vector3d& c = m.vertices[w];
    const bool cycle = open_ends == 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i + 1 < chain.size(); ++i)
      normal += (m.vertices[static_cast<std::size_t>(chain[i])] - c)
                    .cross(m.vertices[static_cast<std::size_t>(chain[i + 1])] - c);
    if (covers_once(m, c, chain, cycle, normal)) {
      ok[w] = 1;
      continue;
    }
    normal.setZero();
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const Eigen::Vector3d u = m.vertices[static_cast<std::size_t>(chain[i])] - c,
                            v = m.vertices[static_cast<std::size_t>(chain[i + 1])] - c, x = u.cross(v);
      const double xn = x.norm();
      if (xn > 0) normal += x * (std::atan2(xn, u.dot(v)) / xn);
    }
    ok[w] = covers_once(m, c, chain, cycle, normal);
  }
  });
  return ok;
}

void visit_face_pairs(const TriMesh& m, const std::vector<int>& faces, const std::function<void(int, int)>& visit) {
  if (faces.size() < 2) return;
  std::vector<FBox> boxes(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& t = m.faces[static_cast<std::size_t>(faces[i])];
    FBox& b = boxes[i];
    for (int k = 0; k < 3; ++k) {
      const double x0 = m.vertices[static_cast<std::size_t>(t[0])][k],
                   x1 = m.vertices[static_cast<std::size_t>(t[1])][k],
                   x2 = m.vertices[static_cast<std::size_t>(t[2])][k];
      b.lo[k] = down(std::min({x0, x1, x2}));
      b.hi[k] = up(std::max({x0, x1, x2}));
    }
  }
  const std::vector<char> fan = fan_vertices(m, faces);
  std::vector<int> order;
  const std::vector<Node> nodes = build(boxes, order);
  // By position in the order: boxes, faces, corners.
  std::vector<FBox> box(order.size());
  std::vector<int> face(order.size());
  std::vector<std::array<int, 3>> tri(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    box[i] = boxes[static_cast<std::size_t>(order[i])];
    face[i] = faces[static_cast<std::size_t>(order[i])];
    tri[i] = m.faces[static_cast<std::size_t>(face[i])];
  }
  boxes = std::vector<FBox>();
  using Pairs = std::vector<std::pair<int, int>>;
  const auto consider = [&](int i, int j) {  // boxes i and j overlap
    const auto &s = tri[static_cast<std::size_t>(i)], &t = tri[static_cast<std::size_t>(j)];
    // Faces meeting at a vertex whose fan passed, or along an edge with such an end, meet only
    // where they share (fan_vertices); faces with no corner in common that an axis separates
    // do not meet; the exact test decides the others. (Without branches up to the
    // common outcome: most pairs are neighbours around a vertex that passed.)
    int shared = 0;
    bool passed = false;
    for (int a : s) {
      const bool in = (a == t[0]) | (a == t[1]) | (a == t[2]);
      shared += in;
      passed |= in & (fan[static_cast<std::size_t>(a)] != 0);
    }
    if (passed & (shared < 3)) return;
    const int f = face[static_cast<std::size_t>(i)], g = face[static_cast<std::size_t>(j)];
    if (shared == 0 && separated(m, s, t)) return;
    visit(std::min(f, g), std::max(f, g));
  };
  // Each leaf's boxes side by side (empty boxes pad a short leaf), so that one face's box is
  // tested against a whole leaf in a few vector compares, and only overlaps branch.
  struct LeafBoxes {
    std::array<float, kLeaf> lo[3], hi[3];
  };
  std::vector<LeafBoxes> leaf_boxes;  // by node index: the leaves are the first nodes
  for (std::size_t k = 0; k < nodes.size() && nodes[k].leaf(); ++k) {
    LeafBoxes lb;
    for (int c = 0; c < 3; ++c) {
      lb.lo[c].fill(INFINITY);
      lb.hi[c].fill(-INFINITY);
    }
    for (int i = nodes[k].begin; i < nodes[k].end; ++i)
      for (int c = 0; c < 3; ++c) {
        lb.lo[c][static_cast<std::size_t>(i - nodes[k].begin)] = box[static_cast<std::size_t>(i)].lo[c];
        lb.hi[c][static_cast<std::size_t>(i - nodes[k].begin)] = box[static_cast<std::size_t>(i)].hi[c];
      }
    leaf_boxes.push_back(lb);
  }
  const auto leaf_pairs = [&](int na, int nb) {
    const Node &a = nodes[static_cast<std::size_t>(na)], &b = nodes[static_cast<std::size_t>(nb)];
    const LeafBoxes& lb = leaf_boxes[static_cast<std::size_t>(nb)];
    for (int i = a.begin; i < a.end; ++i) {
      const FBox& x = box[static_cast<std::size_t>(i)];
      unsigned hits = 0;
      for (int j = 0; j < kLeaf; ++j) {
        const std::size_t u = static_cast<std::size_t>(j);
        const bool hit = (x.lo[0] <= lb.hi[0][u]) & (lb.lo[0][u] <= x.hi[0]) & (x.lo[1] <= lb.hi[1][u]) &
                         (lb.lo[1][u] <= x.hi[1]) & (x.lo[2] <= lb.hi[2][u]) & (lb.lo[2][u] <= x.hi[2]);
        hits |= static_cast<unsigned>(hit) << j;
      }
      if (na == nb) hits &= ~((2u << (i - a.begin)) - 1u);  // within a leaf: each pair once
      for (; hits != 0; hits &= hits - 1) consider(i, b.begin + __builtin_ctz(hits));
    }
  };
  // Node pairs whose boxes overlap (a == b: the node against itself), children tested before
  // they are pushed. The first levels are expanded here; the pairs they leave are traversed
  // in parallel.
  const auto meets = [&](int a, int b) {
    return overlap(nodes[static_cast<std::size_t>(a)].box, nodes[static_cast<std::size_t>(b)].box);
  };
  const auto step = [&](int ia, int ib, Pairs& next) {
    const Node &a = nodes[static_cast<std::size_t>(ia)], &b = nodes[static_cast<std::size_t>(ib)];
    if (ia == ib) {
      if (a.leaf()) {
        leaf_pairs(ia, ia);
        return;
      }
      next.emplace_back(a.left, a.left);
      next.emplace_back(a.right, a.right);
      if (meets(a.left, a.right)) next.emplace_back(a.left, a.right);
    } else if (a.leaf() && b.leaf()) {
      leaf_pairs(ia, ib);
    } else if (a.leaf() || (!b.leaf() && b.end - b.begin > a.end - a.begin)) {
      if (meets(ia, b.left)) next.emplace_back(ia, b.left);
      if (meets(ia, b.right)) next.emplace_back(ia, b.right);
    } else {
      if (meets(a.left, ib)) next.emplace_back(a.left, ib);
      if (meets(a.right, ib)) next.emplace_back(a.right, ib);
    }
  };
  constexpr std::size_t kTasks = 64;
  Pairs seeds{{static_cast<int>(nodes.size()) - 1, static_cast<int>(nodes.size()) - 1}};
  for (int round = 0; round < 8 && !seeds.empty() && seeds.size() < kTasks; ++round) {
    Pairs next;
    for (const auto& [a, b] : seeds) step(a, b, next);
    seeds.swap(next);
  }
  tbb::parallel_for(std::size_t(0), seeds.size(), [&](std::size_t k) {
    Pairs stack{seeds[k]};
    while (!stack.empty()) {
      const auto [ia, ib] = stack.back();
      stack.pop_back();
      step(ia, ib, stack);
    }
  });
}

}  // namespace grft::mesh::detail
