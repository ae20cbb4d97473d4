#include "grft/dem/surface_elements.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "grft/body/trimesh.hpp"
#include "grft/dem/intrusion.hpp"
#include "grft/dem/stats.hpp"
#include "grft/error.hpp"
#include "grft/plane/section.hpp"

namespace grft::dem {

namespace {
// Block errors of the per-element means: the body's own statistics use 10 blocks (stats.hpp),
// and a window needs two samples a block at least for the error to mean anything.
constexpr std::size_t kBlocks = 10;
constexpr std::size_t kMinSamplesForError = 2 * kBlocks;
}  // namespace

std::size_t SurfaceElements::nearest_piece(double x, double z) const {
  std::size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < a.size(); ++e) {
    const double ax = a[e].x(), az = a[e].z(), ex = b[e].x() - ax, ez = b[e].z() - az;
    const double len2 = ex * ex + ez * ez;
    const double t = std::clamp(((x - ax) * ex + (z - az) * ez) / len2, 0.0, 1.0);
    const double dx = x - ax - t * ex, dz = z - az - t * ez, d = dx * dx + dz * dz;
    if (d < bd) {
      bd = d;
      best = e;
    }
  }
  return best;
}

SurfaceElements outline_elements(const CrossSection& section, double max_length) {
  require(
      std::isfinite(max_length) && max_length > 0.0,
      "surface elements: the largest piece length must be positive and finite (m), got " + std::to_string(max_length));
  const auto [lo, hi] = section.bounds();
  const double reach = std::max(lo.norm(), hi.norm());
  // Arcs at about max_length a step (a turn of the bounding radius), at least 16 a turn.
  const double turns = std::ceil(2.0 * 3.14159265358979323846 * reach / max_length);
  require(turns < 1e6, "surface elements: " + std::to_string(turns) + " pieces a turn; give a longer piece length");
  const auto& v = section.discretise(std::max(16, static_cast<int>(turns))).vertices;
  SurfaceElements el;
  el.dim = 2;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d p = v[i], q = v[(i + 1) % v.size()], e = q - p;
    const double len = e.norm();
    if (len == 0.0) continue;
    const int parts = std::max(1, static_cast<int>(std::ceil(len / max_length - 1e-9)));
    const Eigen::Vector3d n(e.y() / len, 0.0, -e.x() / len);  // outward for a counter-clockwise outline
    for (int k = 0; k < parts; ++k) {
      const Eigen::Vector2d s = p + e * (static_cast<double>(k) / parts),
                            t = p + e * (static_cast<double>(k + 1) / parts);
      el.a.emplace_back(s.x(), 0.0, s.y());
      el.b.emplace_back(t.x(), 0.0, t.y());
      el.centroid.emplace_back(0.5 * (s.x() + t.x()), 0.0, 0.5 * (s.y() + t.y()));
      el.normal.push_back(n);
      el.area.push_back(len / parts);
    }
  }
  return el;
}

SurfaceElements mesh_elements(const TriMesh& mesh) {
  SurfaceElements el;
  el.dim = 3;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& p = mesh.vertices[f[0]];
    const Eigen::Vector3d& q = mesh.vertices[f[1]];
    const Eigen::Vector3d& r = mesh.vertices[f[2]];
    const Eigen::Vector3d c = (q - p).cross(r - p);
    const double twice = c.norm();
    el.centroid.push_back((p + q + r) / 3.0);
    el.normal.push_back(twice > 0.0 ? Eigen::Vector3d(c / twice) : Eigen::Vector3d::Zero());
    el.area.push_back(0.5 * twice);
  }
  return el;
}

std::vector<std::size_t> element_window(const IntrusionResult& r, const SegmentSummary& s, double half_band) {
  std::vector<std::size_t> out;
  if (s.has_fit) {
    for (std::size_t k = s.first; k < s.end; ++k)
      if (std::abs(r.depth[k] - s.fit.depth_mid) <= half_band) out.push_back(k);
    return out;
  }
  const std::size_t from = s.has_stats && !s.depth_varying ? s.steady_from : s.first;
  for (std::size_t k = from; k < s.end; ++k) out.push_back(k);
  return out;
}

std::vector<ElementMean> element_means(const SurfaceElements& el, const std::vector<std::size_t>& samples) {
  const std::size_t n = el.size(), ns = el.samples();
  for (const std::size_t k : samples)
    require(k < ns, "surface elements: sample " + std::to_string(k) + " of " + std::to_string(ns) + " asked for");
  std::vector<ElementMean> out(n);
  if (samples.empty()) return out;
  std::vector<double> series(samples.size());
  const double inv = 1.0 / static_cast<double>(samples.size());
  for (std::size_t e = 0; e < n; ++e) {
    ElementMean& m = out[e];
    for (const std::size_t k : samples) {
      m.force += el.force_at(k, e);
      m.depth += el.depth_at(k, e);
    }
    m.force *= inv;
    m.depth *= inv;
    for (int c = 0; c < 3; ++c) {
      if (samples.size() < kMinSamplesForError) {
        m.error[c] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      for (std::size_t i = 0; i < samples.size(); ++i) series[i] = el.force_at(samples[i], e)[c];
      m.error[c] = block_mean(series, 0, kBlocks).stderr_;
    }
  }
  return out;
}

}  // namespace grft::dem
