#pragma once
/// \file dem/mesh_intruder.hpp
/// A rigid intruder given as a closed triangle mesh (grft::TriMesh: a primitive, or a mesh file
/// through grft::mesh), for 3D beds and for prisms spanning the periodic slab. Moved
/// kinematically: a position, a rotation, a velocity and an angular velocity, all 3D.
///
/// Contact resolution (a grain of radius r centred at p, body coordinates), at the closest
/// feature without double counting across shared edges and vertices:
///  - each triangle near p gives its closest point (Ericson, Real-Time Collision Detection,
///    5.1.5) and the feature it lies on: the face's interior, one of its edges, or a vertex;
///  - a face interior touches the grain if p is on the face's outer side within r;
///  - an edge touches it if both faces sharing the edge have their closest point on that edge
///    (p is in the edge's outer wedge: a convex edge; a concave one never qualifies, the faces'
///    interiors do instead);
///  - a vertex touches it if every face around it has its closest point at that vertex;
///  - of these, the deepest first, and a further one only if its normal is more than
///    kMergeAngle (intruder.hpp) from every kept one.
/// The mesh must be closed, two-manifold and consistently oriented with outward normals
/// (volume > 0): the constructor welds vertices closer than 1e-9 of its size (the copies that
/// primitives and STL files keep per face), then checks it and names the first edge that fails.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "grft/dem/intruder.hpp"
#include "grft/body/trimesh.hpp"

namespace grft::dem {

/// One step of a kinematic body's motion, as World::step moves a mesh intruder: its origin by
/// v dt, then the body turned about its origin by |w| dt about w (world frame). The exports to
/// other engines replay the same steps for their record of the body's pose.
inline void advance_pose(Eigen::Vector3d& position, Eigen::Matrix3d& rotation, const Eigen::Vector3d& velocity,
                         const Eigen::Vector3d& omega, double dt) {
  position += dt * velocity;
  const double wn = omega.norm();
  if (wn > 0.0) rotation = Eigen::AngleAxisd(wn * dt, omega / wn).toRotationMatrix() * rotation;
}

struct MeshContact {
  Eigen::Vector3d point;   ///< the surface point (body coordinates)
  Eigen::Vector3d normal;  ///< unit, from the surface point towards the grain centre
  double distance = 0;
};

class MeshIntruder {
 public:
  /// Throws InputError naming the defect unless the mesh is closed, two-manifold, consistently
  /// oriented and outward, with finite vertices and no degenerate face.
  explicit MeshIntruder(const TriMesh& mesh, std::string name = "mesh");

  /// The contacts of a grain of radius r centred at p (body coordinates), at most
  /// kMaxGrainContacts. Not thread-safe (it uses scratch marks of the instance).
  int contacts(const Eigen::Vector3d& p, double r, MeshContact* out) const;
  /// Whether p (body coordinates) is inside the closed surface (generalised winding number:
  /// the solid angles of all faces sum to 4 pi inside, 0 outside). O(faces): for insertion.
  bool contains(const Eigen::Vector3d& p) const;
  /// Whether p is inside, decided from the closest feature within `reach` of p (its
  /// angle-weighted pseudo-normal; Baerentzen & Aanaes 2005); false if no face is that close.
  /// The check of a run (cheap: a local query).
  bool inside_near_surface(const Eigen::Vector3d& p, double reach) const;
  /// The distance from p (body coordinates) to the closest point of the surface, if it is less
  /// than `reach`; else `reach`. Zero for a point on the surface (where contacts() has no
  /// normal to give): the insertion's test of a grain that touches the body.
  double surface_distance(const Eigen::Vector3d& p, double reach) const;

  Eigen::Vector3d lo() const { return lo_; }
  Eigen::Vector3d hi() const { return hi_; }
  double bounding_radius() const { return radius_; }
  const std::string& name() const { return name_; }
  const TriMesh& mesh() const { return mesh_; }
  /// The face (of mesh()) nearest a body-frame point on or near the surface, as a contact's
  /// point is: the face of the closest feature within reach (m); -1 if none is that close.
  int face_at(const Eigen::Vector3d& p, double reach) const { return nearest(p, reach).face; }

  Eigen::Vector3d to_body(const Eigen::Vector3d& world) const { return rotation.transpose() * (world - position); }
  Eigen::Vector3d to_world_dir(const Eigen::Vector3d& body) const { return rotation * body; }

  Eigen::Vector3d position = Eigen::Vector3d::Zero();   ///< world position of the body origin (m)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< body to world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();   ///< m/s
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();      ///< rad/s, world frame

 private:
  // Feature of a closest point: 0 face interior, 1..3 edge (ab, bc, ca), 4..6 vertex (a, b, c).
  int closest(int f, const Eigen::Vector3d& p, Eigen::Vector3d& q) const;
  void query(const Eigen::Vector3d& p, double reach) const;  // fills hits_ with faces near p
  // The closest point of the surface to p within reach: its distance (reach if none), face
  // (-1 if none), feature (as closest()) and the point. surface_distance and inside_near_surface.
  struct Nearest {
    double distance = 0.0;
    int face = -1, feature = 0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
  };
  Nearest nearest(const Eigen::Vector3d& p, double reach) const;
  TriMesh mesh_;
  std::string name_;
  std::vector<Eigen::Vector3d> normal_;          // per face, outward unit
  std::vector<std::array<int, 3>> face_edges_;   // per face: edge ids of ab, bc, ca
  std::vector<int> valence_;                     // per vertex: faces around it
  std::vector<Eigen::Vector3d> edge_normal_, vertex_normal_;  // pseudo-normals
  // Uniform grid of face ids over the body's bounds.
  Eigen::Vector3d lo_, hi_, grid_lo_;
  double cell_ = 0, radius_ = 0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<int> cell_start_, cell_faces_;
  mutable std::vector<int> mark_, hits_;
  mutable int stamp_ = 0;
};

}  // namespace grft::dem
