#include "grft/body/mesh_topology.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>

#include "grft/angles.hpp"

namespace grft {

namespace {

using Eigen::Vector3d;

// One side of an edge: face f's slot k goes from vertex u to vertex v.
struct HalfEdge {
  std::uint64_t key;  // (min vertex) << 32 | (max vertex)
  int face;
  std::int8_t slot;
  std::int8_t up;  // 1 when u < v (the face runs from the edge's lower vertex to the higher)
};

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

bool repeated(const std::array<int, 3>& t) { return t[0] == t[1] || t[1] == t[2] || t[2] == t[0]; }

Vector3d face_normal(const TriMesh& m, int f) {  // |n| = 2 area
  const auto& t = m.faces[f];
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
}

// Solid angle / (4 pi) of triangle abc seen from p (signed by its winding).
double solid_fraction(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& p) {
  const Vector3d A = a - p, B = b - p, C = c - p;
  const double la = A.norm(), lb = B.norm(), lc = C.norm();
  const double num = A.dot(B.cross(C));
  const double den = la * lb * lc + A.dot(B) * lc + B.dot(C) * la + C.dot(A) * lb;
  return std::atan2(num, den) / (2.0 * kPi);
}

double winding(const TriMesh& m, const std::vector<int>& faces, const Vector3d& p, const std::vector<char>* flip) {
  double w = 0;
  for (int f : faces) {
    const auto& t = m.faces[f];
    const double s = solid_fraction(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], p);
    w += (flip && (*flip)[f]) ? -s : s;
  }
  return w;
}

// Faces around edge (a, b) paired by angle: each pair bounds a wedge that is behind both
// faces' normals (as wound, with the flips known so far), so that the wedge is solid.
// Returns the pairs; faces left over stay unpaired.
std::vector<std::pair<int, int>> pair_by_angle(const TriMesh& m, const std::vector<HalfEdge>& group) {
  const auto& h0 = group.front();
  const int a = static_cast<int>(h0.key >> 32), b = static_cast<int>(h0.key & 0xffffffffu);
  const Vector3d pa = m.vertices[a], axis = (m.vertices[b] - pa).normalized();
  Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  struct Around {
    double angle;
    int face;
    Vector3d n;
  };
  std::vector<Around> faces;
  for (const auto& h : group) {
    const auto& t = m.faces[h.face];
    const int c = t[(h.slot + 2) % 3];
    Vector3d r = m.vertices[c] - pa;
    r -= r.dot(axis) * axis;
    faces.push_back({std::atan2(r.dot(e2), r.dot(e1)), h.face, face_normal(m, h.face).normalized()});
  }
  std::sort(faces.begin(), faces.end(), [](const Around& x, const Around& y) { return x.angle < y.angle; });
  const std::size_t n = faces.size();
  // The wedge from face i to face i+1 (counter-clockwise about the axis) is solid when its
  // bisector lies behind both normals.
  const auto solid = [&](std::size_t i) {
    const Around &p = faces[i], &q = faces[(i + 1) % n];
    double span = q.angle - p.angle;
    if (span <= 0) span += 2 * kPi;
    const double mid = p.angle + 0.5 * span;
    const Vector3d d = std::cos(mid) * e1 + std::sin(mid) * e2;
    return d.dot(p.n) < 0 && d.dot(q.n) < 0;
  };
  std::vector<std::pair<int, int>> best;
  for (std::size_t offset = 0; offset < 2; ++offset) {
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t i = offset; i + 1 < n + offset; i += 2)
      if (solid(i % n)) pairs.emplace_back(faces[i % n].face, faces[(i + 1) % n].face);
    if (pairs.size() > best.size()) best = std::move(pairs);
  }
  return best;
}

}  // namespace

bool MeshTopology::closed() const {
  return std::all_of(pieces.begin(), pieces.end(), [](const MeshPiece& p) { return p.closed(); });
}

std::size_t MeshTopology::outer_pieces() const {
  return static_cast<std::size_t>(
      std::count_if(pieces.begin(), pieces.end(), [](const MeshPiece& p) { return p.depth == 0; }));
}

double winding_number(const TriMesh& mesh, const std::vector<int>& faces, const Eigen::Vector3d& p) {
  return winding(mesh, faces, p, nullptr);
}

MeshTopology analyse_topology(const TriMesh& m, const TopologyOptions& opt) {
  MeshTopology topo;
  const int nf = static_cast<int>(m.faces.size());
  topo.piece_of_face.assign(nf, -1);
  topo.flip.assign(nf, 0);

  // Vertices at the same coordinates are one vertex (an STL-like array repeats them per face,
  // a gridded primitive per side): topology by position, not by index.
  std::vector<int> same_as(m.vertices.size());
  if (opt.welded) {
    std::iota(same_as.begin(), same_as.end(), 0);
  } else {
    struct P {  // copied together: the sort stays in cache
      double x, y, z;
      int i;
    };
    std::vector<P> order(m.vertices.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = {m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z(), static_cast<int>(i)};
    std::sort(order.begin(), order.end(), [](const P& p, const P& q) {
      return p.x != q.x ? p.x < q.x : (p.y != q.y ? p.y < q.y : (p.z != q.z ? p.z < q.z : p.i < q.i));
    });
    for (std::size_t i = 0; i < order.size(); ++i) {
      const bool same =
          i > 0 && order[i].x == order[i - 1].x && order[i].y == order[i - 1].y && order[i].z == order[i - 1].z;
      same_as[order[i].i] = same ? same_as[order[i - 1].i] : order[i].i;
    }
  }
  const auto canonical = [&](int f) {
    const auto& t = m.faces[f];
    return std::array<int, 3>{same_as[t[0]], same_as[t[1]], same_as[t[2]]};
  };
  std::vector<HalfEdge> he;
  he.reserve(3 * static_cast<std::size_t>(nf));
  std::vector<char> used(m.vertices.size(), 0);
  for (int f = 0; f < nf; ++f) {
    const auto t = canonical(f);
    if (repeated(t)) {
      topo.repeated_index_faces.push_back(f);
      continue;
    }
    const double a2 = face_normal(m, f).norm();
    if (!(a2 > 0)) topo.zero_area_faces.push_back(f);
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::uint32_t>(t[k]), v = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      used[u] = 1;
      he.push_back({(static_cast<std::uint64_t>(std::min(u, v)) << 32) | std::max(u, v), f, static_cast<std::int8_t>(k),
                    static_cast<std::int8_t>(u < v)});
    }
  }
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (same_as[v] == static_cast<int>(v) && !used[v]) ++topo.unused_vertices;
  // Sorted by key, then (face, slot): `he` is in (face, slot) order already, so a stable sort
  // by key gives it. Counting sort by the lower vertex (O(n), where std::sort of 100k half-edges
  // was a fifth of a 33k-triangle mesh check), then insertion sort by the higher one within
  // each vertex's few edges.
  {
    std::vector<std::uint32_t> start(m.vertices.size() + 1, 0);
    for (const HalfEdge& h : he) ++start[(h.key >> 32) + 1];
    for (std::size_t v = 0; v < m.vertices.size(); ++v) start[v + 1] += start[v];
    std::vector<HalfEdge> sorted(he.size());
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (const HalfEdge& h : he) sorted[fill[h.key >> 32]++] = h;
    }
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
      for (std::uint32_t i = start[v] + 1; i < start[v + 1]; ++i)
        for (std::uint32_t k = i; k > start[v] && sorted[k - 1].key > sorted[k].key; --k)
          std::swap(sorted[k - 1], sorted[k]);
    he.swap(sorted);
  }

  // Partner (face, slot) across each edge slot, and whether the two run the edge the same way
  // (then one must be reversed to agree).
  std::vector<int> partner(3 * static_cast<std::size_t>(nf), -1);  // 3 * face + slot
  std::vector<char> same(3 * static_cast<std::size_t>(nf), 0);
  std::vector<char> border(3 * static_cast<std::size_t>(nf), 0);
  UnionFind pieces(static_cast<std::size_t>(nf));
  const auto link = [&](const HalfEdge& x, const HalfEdge& y) {
    const std::size_t i = 3 * static_cast<std::size_t>(x.face) + x.slot,
                      j = 3 * static_cast<std::size_t>(y.face) + y.slot;
    partner[i] = static_cast<int>(j);
    partner[j] = static_cast<int>(i);
    same[i] = same[j] = x.up == y.up;
    pieces.unite(x.face, y.face);
  };
  std::vector<HalfEdge> group;
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    group.assign(he.begin() + static_cast<std::ptrdiff_t>(i), he.begin() + static_cast<std::ptrdiff_t>(j));
    i = j;
    if (group.size() == 1) {
      border[3 * static_cast<std::size_t>(group[0].face) + group[0].slot] = 1;
    } else if (group.size() == 2) {
      link(group[0], group[1]);
    } else if (opt.pair_non_manifold) {
      ++topo.paired_non_manifold_edges;
      const auto pairs = pair_by_angle(m, group);
      std::vector<char> paired(group.size(), 0);
      for (const auto& pr : pairs) {
        std::size_t x = 0, y = 0;
        for (std::size_t k = 0; k < group.size(); ++k) {
          if (group[k].face == pr.first) x = k;
          if (group[k].face == pr.second) y = k;
        }
        link(group[x], group[y]);
        paired[x] = paired[y] = 1;
      }
      // Faces left over (a fin, an odd count) keep the edge a defect, named as such.
      int left = 0, face = -1;
      for (std::size_t k = 0; k < group.size(); ++k)
        if (!paired[k]) {
          ++left;
          if (face < 0) face = group[k].face;
          for (std::size_t q = 0; q < group.size(); ++q) pieces.unite(group[k].face, group[q].face);
        }
      if (left) {
        NonManifoldEdge e;
        e.a = static_cast<int>(group[0].key >> 32);
        e.b = static_cast<int>(group[0].key & 0xffffffffu);
        e.faces = static_cast<int>(group.size());
        e.face = face;
        topo.non_manifold_edges.push_back(e);
      }
    } else {
      NonManifoldEdge e;
      e.a = static_cast<int>(group[0].key >> 32);
      e.b = static_cast<int>(group[0].key & 0xffffffffu);
      e.faces = static_cast<int>(group.size());
      e.face = group[0].face;
      topo.non_manifold_edges.push_back(e);
      for (std::size_t k = 1; k < group.size(); ++k) pieces.unite(group[0].face, group[k].face);
    }
  }

  // Pieces, numbered by their first face.
  std::vector<int> root_piece(static_cast<std::size_t>(nf), -1);
  for (int f = 0; f < nf; ++f) {
    if (repeated(canonical(f))) continue;
    const int r = pieces.find(f);
    if (root_piece[r] < 0) {
      root_piece[r] = static_cast<int>(topo.pieces.size());
      MeshPiece p;
      p.first_face = f;
      p.lo = p.hi = m.vertices[m.faces[f][0]];
      topo.pieces.push_back(p);
    }
    topo.piece_of_face[f] = root_piece[r];
  }
  for (const auto& e : topo.non_manifold_edges) ++topo.pieces[topo.piece_of_face[e.face]].non_manifold_edges;
  topo.paired_non_manifold_edges -= std::min(topo.paired_non_manifold_edges, topo.non_manifold_edges.size());

  // Winding: a breadth-first walk over paired edges from each piece's first face (and from
  // the first face of any part joined to it only through non-manifold edges).
  std::vector<char> seen(static_cast<std::size_t>(nf), 0);
  std::vector<int> queue;
  for (int f0 = 0; f0 < nf; ++f0) {
    if (seen[f0] || topo.piece_of_face[f0] < 0) continue;
    MeshPiece& piece = topo.pieces[topo.piece_of_face[f0]];
    seen[f0] = 1;
    queue.assign(1, f0);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int f = queue[q];
      for (int k = 0; k < 3; ++k) {
        const int j = partner[3 * static_cast<std::size_t>(f) + k];
        if (j < 0) continue;
        const int g = j / 3;
        const char want = static_cast<char>(topo.flip[f] ^ same[3 * static_cast<std::size_t>(f) + k]);
        if (!seen[g]) {
          seen[g] = 1;
          topo.flip[g] = want;
          queue.push_back(g);
        } else if (topo.flip[g] != want && f < g) {
          ++piece.inconsistent_edges;
        }
      }
    }
  }

  // Measures.
  for (int f = 0; f < nf; ++f) {
    const int p = topo.piece_of_face[f];
    if (p < 0) continue;
    MeshPiece& piece = topo.pieces[p];
    const auto& t = m.faces[f];
    ++piece.faces;
    if (topo.flip[f]) ++piece.faces_flipped;
    const Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    for (const Vector3d* v : {&a, &b, &c}) {
      piece.lo = piece.lo.cwiseMin(*v);
      piece.hi = piece.hi.cwiseMax(*v);
    }
    const double area = 0.5 * (b - a).cross(c - a).norm();
    piece.area += area;
    topo.total_area += area;
    const double vol = a.dot(b.cross(c)) / 6.0;
    piece.volume += topo.flip[f] ? -vol : vol;
    for (int k = 0; k < 3; ++k)
      if (border[3 * static_cast<std::size_t>(f) + k]) ++piece.border_edges;
  }

  // Holes: chains of border edges, followed in the faces' agreed winding.
  struct Border {
    int u, v, face;
  };
  std::vector<Border> borders;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (border[3 * static_cast<std::size_t>(f) + k]) {
        const auto t = canonical(f);
        int u = t[k], v = t[(k + 1) % 3];
        if (topo.flip[f]) std::swap(u, v);
        borders.push_back({u, v, f});
      }
  std::sort(borders.begin(), borders.end(), [](const Border& x, const Border& y) { return x.u < y.u; });
  for (const Border& b : borders) {
    topo.border_vertices.push_back(b.u);
    topo.border_vertices.push_back(b.v);
  }
  std::sort(topo.border_vertices.begin(), topo.border_vertices.end());
  topo.border_vertices.erase(std::unique(topo.border_vertices.begin(), topo.border_vertices.end()),
                             topo.border_vertices.end());
  std::vector<char> walked(borders.size(), 0);
  // The next unwalked border edge from u in the same piece (pieces may touch at a vertex).
  const auto next_from = [&](int u, int piece) -> std::ptrdiff_t {
    auto it = std::lower_bound(borders.begin(), borders.end(), u, [](const Border& x, int val) { return x.u < val; });
    for (; it != borders.end() && it->u == u; ++it)
      if (!walked[static_cast<std::size_t>(it - borders.begin())] && topo.piece_of_face[it->face] == piece)
        return it - borders.begin();
    return -1;
  };
  for (std::size_t s = 0; s < borders.size(); ++s) {
    if (walked[s]) continue;
    BorderLoop loop;
    loop.face = borders[s].face;
    loop.lo = loop.hi = m.vertices[borders[s].u];
    std::ptrdiff_t cur = static_cast<std::ptrdiff_t>(s);
    while (cur >= 0) {
      walked[static_cast<std::size_t>(cur)] = 1;
      const Border& e = borders[static_cast<std::size_t>(cur)];
      ++loop.edges;
      loop.length += (m.vertices[e.v] - m.vertices[e.u]).norm();
      loop.lo = loop.lo.cwiseMin(m.vertices[e.v]);
      loop.hi = loop.hi.cwiseMax(m.vertices[e.v]);
      if (e.v == borders[s].u) break;
      cur = next_from(e.v, topo.piece_of_face[loop.face]);
    }
    topo.pieces[topo.piece_of_face[loop.face]].holes.push_back(loop);
  }

  // Nesting: a piece (closed or not) lies inside a closed one when its box does and a point of
  // it (the centroid of its largest face) has a winding number of magnitude > 1/2 there.
  std::vector<std::vector<int>> faces_of(topo.pieces.size());
  std::vector<int> largest(topo.pieces.size(), -1);
  std::vector<double> largest_area(topo.pieces.size(), -1);
  for (int f = 0; f < nf; ++f) {
    const int p = topo.piece_of_face[f];
    if (p < 0) continue;
    faces_of[p].push_back(f);
    const double a2 = face_normal(m, f).norm();
    if (a2 > largest_area[p]) {
      largest_area[p] = a2;
      largest[p] = f;
    }
  }
  const std::size_t np = topo.pieces.size();
  for (std::size_t q = 0; q < np; ++q) {
    MeshPiece& inner = topo.pieces[q];
    if (np < 2) continue;
    const auto& t = m.faces[largest[q]];
    const Vector3d point = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    double smallest = 0;
    for (std::size_t p = 0; p < np; ++p) {
      const MeshPiece& outer = topo.pieces[p];
      if (p == q || !outer.closed()) continue;
      if ((inner.lo.array() < outer.lo.array()).any() || (inner.hi.array() > outer.hi.array()).any()) continue;
      if (std::abs(winding(m, faces_of[p], point, &topo.flip)) <= 0.5) continue;
      ++inner.depth;
      if (inner.enclosed_by < 0 || std::abs(outer.volume) < smallest) {
        inner.enclosed_by = static_cast<int>(p);
        smallest = std::abs(outer.volume);
      }
    }
  }
  // Closed outer pieces are wound outward.
  for (std::size_t p = 0; p < np; ++p) {
    const MeshPiece& piece = topo.pieces[p];
    if (piece.depth == 0 && piece.closed() && piece.volume < 0)
      for (int f : faces_of[p]) topo.flip[f] ^= 1;
  }
  return topo;
}

TriMesh outer_body(const TriMesh& mesh, const MeshTopology& topo) {
  TriMesh out;
  out.vertices = mesh.vertices;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const int p = topo.piece_of_face[f];
    if (p < 0 || topo.pieces[p].depth > 0) continue;
    auto t = mesh.faces[f];
    if (topo.flip[f]) std::swap(t[1], t[2]);
    out.faces.push_back(t);
  }
  return out;
}

std::vector<int> orient_open_pieces(const TriMesh& mesh, MeshTopology& topo, int samples) {
  std::vector<int> all;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (topo.piece_of_face[f] >= 0 && topo.pieces[topo.piece_of_face[f]].depth == 0) all.push_back(static_cast<int>(f));
  Vector3d lo = Vector3d::Constant(1e300), hi = -lo;
  for (int f : all)
    for (int v : mesh.faces[f]) {
      lo = lo.cwiseMin(mesh.vertices[v]);
      hi = hi.cwiseMax(mesh.vertices[v]);
    }
  const double offset = 1e-4 * (hi - lo).norm();
  std::vector<int> flipped;
  for (std::size_t p = 0; p < topo.pieces.size(); ++p) {
    const MeshPiece& piece = topo.pieces[p];
    if (piece.closed() || piece.depth > 0) continue;
    std::vector<int> mine;
    for (int f : all)
      if (topo.piece_of_face[f] == static_cast<int>(p)) mine.push_back(f);
    const std::size_t stride = std::max<std::size_t>(1, mine.size() / static_cast<std::size_t>(std::max(1, samples)));
    // Jacobson et al.: with outward faces the winding number is about 1 behind a face and
    // about 0 in front of it, with inward faces 0 and -1: the mean level says which.
    double level = 0;
    for (std::size_t i = 0; i < mine.size(); i += stride) {
      const int f = mine[i];
      const auto& t = mesh.faces[f];
      Vector3d n = face_normal(mesh, f);
      const double a2 = n.norm();
      if (!(a2 > 0)) continue;
      n /= a2;
      if (topo.flip[f]) n = -n;
      const Vector3d c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
      level +=
          0.5 * a2 * (winding(mesh, all, c + offset * n, &topo.flip) + winding(mesh, all, c - offset * n, &topo.flip));
    }
    if (level < 0) {
      for (int f : mine) topo.flip[f] ^= 1;
      flipped.push_back(static_cast<int>(p));
    }
  }
  return flipped;
}

std::vector<std::string> body_problems(const TriMesh& mesh, const MeshTopology& topo, bool allow_open) {
  std::vector<std::string> out;
  const auto at = [&](int f) {
    const auto& t = mesh.faces[f];
    const Vector3d c = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    std::ostringstream s;
    s << "face " << f << " at (" << c.x() << ", " << c.y() << ", " << c.z() << ")";
    return s.str();
  };
  for (std::size_t p = 0; p < topo.pieces.size(); ++p) {
    const MeshPiece& piece = topo.pieces[p];
    if (piece.depth > 0) continue;
    std::ostringstream s;
    s << "piece " << p << " (" << piece.faces << " faces from face " << piece.first_face << "): ";
    const std::string head = s.str();
    if (piece.non_manifold_edges) {
      int f = -1;
      for (const auto& e : topo.non_manifold_edges)
        if (topo.piece_of_face[e.face] == static_cast<int>(p)) {
          f = e.face;
          break;
        }
      out.push_back(head + std::to_string(piece.non_manifold_edges) +
                    " edges shared by more than two faces (first at " + at(f) + ")");
    }
    if (piece.inconsistent_edges)
      out.push_back(head + "cannot be wound consistently (" + std::to_string(piece.inconsistent_edges) +
                    " edges disagree: a Moebius-like surface)");
    const std::size_t against = std::min(piece.faces_flipped, piece.faces - piece.faces_flipped);
    if (against && !piece.inconsistent_edges) {
      // Reversed against the first face (whatever outward flip followed): the smaller set.
      const bool minority = piece.faces_flipped <= piece.faces - piece.faces_flipped;
      int f = -1;
      for (std::size_t g = 0; g < mesh.faces.size() && f < 0; ++g)
        if (topo.piece_of_face[g] == static_cast<int>(p) && (topo.flip[g] != topo.flip[piece.first_face]) == minority)
          f = static_cast<int>(g);
      out.push_back(head + std::to_string(against) + " faces wound against their neighbours (first: " + at(f) + ")");
    }
    if (piece.border_edges && !allow_open) {
      const BorderLoop* big = nullptr;
      for (const auto& h : piece.holes)
        if (!big || h.size() > big->size()) big = &h;
      std::ostringstream h;
      h << head << "open: " << piece.holes.size() << (piece.holes.size() == 1 ? " hole" : " holes") << ", "
        << piece.border_edges << " border edges";
      if (big) h << "; the largest, " << big->edges << " edges " << big->size() << " m across, at " << at(big->face);
      out.push_back(h.str());
    }
    if (piece.closed() && piece.volume < 0 && !against)
      out.push_back(head + "wound inward (signed volume " + std::to_string(piece.volume) +
                    " m^3): its normals point into the body");
  }
  return out;
}

}  // namespace grft
