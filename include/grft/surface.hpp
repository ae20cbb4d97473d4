#pragma once
/// \file surface.hpp
/// The immutable element arrays the hot path reads (structure of arrays, body frame).
#include <cstddef>
#include <vector>

#include "grft/trimesh.hpp"

namespace grft {

/// Flat triangular elements of a body, in its own frame. Built once from a TriMesh; faces of
/// zero area (or with non-finite area) carry no force and are dropped (counted in
/// dropped_faces()). Throws InputError for an empty mesh, a face index out of range, or a
/// non-finite vertex, naming it.
class Surface {
 public:
  explicit Surface(const TriMesh& mesh);

  std::size_t size() const { return area_.size(); }
  std::size_t dropped_faces() const { return dropped_; }
  double total_area() const;

  // Element arrays, length size(): centroid c, unit outward normal n, area A, and the radius
  // rho = max distance from centroid to a vertex (bounds the element's vertical extent).
  const double* cx() const { return cx_.data(); }
  const double* cy() const { return cy_.data(); }
  const double* cz() const { return cz_.data(); }
  const double* nx() const { return nx_.data(); }
  const double* ny() const { return ny_.data(); }
  const double* nz() const { return nz_.data(); }
  const double* area() const { return area_.data(); }
  const double* radius() const { return rho_.data(); }
  /// Vertex k (0..2) of element i, body frame.
  void vertex(std::size_t i, int k, double& x, double& y, double& z) const {
    x = v_[9 * i + 3 * k];
    y = v_[9 * i + 3 * k + 1];
    z = v_[9 * i + 3 * k + 2];
  }

 private:
  std::vector<double> cx_, cy_, cz_, nx_, ny_, nz_, area_, rho_, v_;
  std::size_t dropped_ = 0;
};

}  // namespace grft
