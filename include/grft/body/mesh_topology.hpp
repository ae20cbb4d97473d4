#pragma once
/// \file body/mesh_topology.hpp
/// How the faces of a triangle mesh fit together, without CGAL: its pieces (connected through
/// shared edges), their holes, the edges with more than two faces, the winding, and which
/// closed pieces lie inside others (inner shells and cavities, which never touch the medium).
/// Surface runs it on every body (the checks of arrays from C++, C and Python) and grft::mesh
/// builds its report on it. O(F log F) in the faces; no allocation per face beyond the arrays.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "grft/body/trimesh.hpp"

namespace grft {

struct TopologyOptions {
  /// At an edge with more than two faces (two solids touching along an edge, a fin), pair the
  /// faces around the edge by angle, each pair closing a solid wedge between them, so that
  /// each solid is closed on its own (the faces carry no vertex copies: RFT needs none). Off,
  /// such an edge is a defect and its faces are not paired (their piece is not closed).
  bool pair_non_manifold = false;
  /// The caller has made points at the same place one vertex (grft::mesh does): skip that step.
  bool welded = false;
};

/// A closed chain of border edges: a hole.
struct BorderLoop {
  std::size_t edges = 0;
  double length = 0;                                 ///< m
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  ///< its box
  int face = -1;                                     ///< a face on it
  double size() const { return (hi - lo).norm(); }   ///< the box's diagonal (m)
};

/// An edge shared by more than two faces.
struct NonManifoldEdge {
  int a = -1, b = -1;  ///< its vertices
  int faces = 0;       ///< how many faces share it
  int face = -1;       ///< one of them
};

/// A connected component of faces (through edges, manifold or not).
struct MeshPiece {
  int first_face = -1;
  std::size_t faces = 0;
  std::size_t border_edges = 0;        ///< edges with one face (after any pairing)
  std::size_t non_manifold_edges = 0;  ///< edges with more than two faces, left unpaired
  std::size_t inconsistent_edges = 0;  ///< paired edges whose faces could not be wound alike (non-orientable)
  std::size_t faces_flipped = 0;       ///< faces whose winding disagreed with the piece's first face
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  double area = 0;    ///< m^2
  double volume = 0;  ///< signed, with the consistent winding of the first face (m^3; meaningful when closed)
  std::vector<BorderLoop> holes;
  int enclosed_by = -1;  ///< the smallest closed piece that contains this one, -1 if none
  int depth = 0;         ///< how many closed pieces contain it (> 0: it never touches the medium)
  bool closed() const { return border_edges == 0 && non_manifold_edges == 0 && inconsistent_edges == 0; }
  double size() const { return (hi - lo).maxCoeff(); }
  /// Closed and inside another closed piece with its faces pointing away from it (negative
  /// volume as wound): the wall of a void.
  bool cavity() const { return depth > 0 && closed() && volume < 0; }
};

struct MeshTopology {
  std::vector<MeshPiece> pieces;                  ///< in the order of their first face
  std::vector<int> piece_of_face;                 ///< -1 for a face with a repeated vertex index
  /// Per face: reverse it to wind its piece like the piece's first face, and a closed piece
  /// outside all others outward (positive volume). Cavities and inner shells keep their winding.
  std::vector<char> flip;
  std::vector<NonManifoldEdge> non_manifold_edges;  ///< not (wholly) paired (all, when pairing is off)
  std::size_t paired_non_manifold_edges = 0;        ///< edges with > 2 faces wholly paired by angle
  std::vector<int> border_vertices;                 ///< vertices on border edges (sorted, one per position)
  std::vector<int> repeated_index_faces;            ///< faces naming a vertex twice (no edges, no force)
  std::vector<int> zero_area_faces;                 ///< faces of zero area (no force)
  std::size_t unused_vertices = 0;
  double total_area = 0;
  bool closed() const;                ///< every piece closed
  std::size_t outer_pieces() const;   ///< pieces of depth 0
};

/// The analysis. The mesh's indices must be in range (Surface and the readers check them).
MeshTopology analyse_topology(const TriMesh& mesh, const TopologyOptions& opt = {});

/// The body the medium touches: the faces of the pieces of depth 0, wound as `flip` says.
/// Inner shells and cavities are left out.
TriMesh outer_body(const TriMesh& mesh, const MeshTopology& topo);

/// Winding number of the faces `faces` of `mesh` about p (solid angles / 4 pi, Van Oosterom and
/// Strackee): +-1 inside a closed consistently wound surface, 0 outside; generalised (a smooth
/// field) for open surfaces (Jacobson et al. 2013).
double winding_number(const TriMesh& mesh, const std::vector<int>& faces, const Eigen::Vector3d& p);

/// For open pieces: reverses the whole winding of every open piece whose faces point inward
/// on the whole, judged by the winding number of the mesh just in front of and behind its
/// faces (area-weighted over up to `samples` faces per piece). Returns the pieces flipped.
std::vector<int> orient_open_pieces(const TriMesh& mesh, MeshTopology& topo, int samples = 64);

/// One line per problem that makes `topo` unfit as a body (open, non-manifold, non-orientable
/// pieces, an outer piece wound inward), each with where it is; empty if fit. `allow_open`
/// accepts open pieces (they are flagged by the caller).
std::vector<std::string> body_problems(const TriMesh& mesh, const MeshTopology& topo, bool allow_open);

}  // namespace grft
