#pragma once
/// \file mujoco/adapter.hpp
/// grft inside MuJoCo (2.2; Debian libmujoco-dev): resistive forces on mesh geoms, evaluated at
/// every passive-force computation from the geoms' poses and velocities and added to
/// qfrc_passive, so every integrator and mj_forward see them as part of the model.
///
/// Frames: MuJoCo re-centres every mesh on its centre of mass and turns it onto its principal
/// axes when it compiles the model; the geom frame is that re-centred frame. The adapter reads
/// the compiled mesh (mesh_vert, mesh_face: vertices in the geom frame) and evaluates it at the
/// geom's pose (geom_xpos, geom_xmat) with the geom frame's velocity (mj_objectVelocity), so
/// the re-centring needs no bookkeeping. The wrench is applied at the geom origin on its body
/// (mj_applyFT), torque included.
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "grft/body/evaluator.hpp"

namespace grft::mujoco {

/// One mesh geom and the medium it moves in.
struct GeomSpec {
  std::string geom;  ///< MJCF name of a geom of type mesh
  Medium3D medium;
};

/// What the adapter did for one geom at the last evaluation (world frame).
struct GeomState {
  int geom = -1, body = -1;
  Pose pose;
  Twist twist;
  Wrench3D wrench;  ///< about the geom origin
};

class Adapter {
 public:
  /// Builds one evaluator per geom from the compiled model's mesh. Throws InputError for an
  /// unknown geom name, a geom that is not a mesh, or a mesh that is not closed and outward
  /// (negative or zero volume).
  Adapter(const mjModel* m, std::vector<GeomSpec> geoms, EvalOptions options = {});
  ~Adapter();
  Adapter(const Adapter&) = delete;
  Adapter& operator=(const Adapter&) = delete;

  /// Evaluates every geom at d's current kinematics (positions and velocities must be computed:
  /// inside mjcb_passive they are) and adds the wrenches to d->qfrc_passive. No allocation,
  /// no exception (a state grft flags, e.g. a non-finite pose, contributes nothing and keeps
  /// its flags in state()).
  void apply(const mjModel* m, mjData* d) noexcept;

  /// Makes this adapter MuJoCo's passive-force callback (mjcb_passive is one global pointer:
  /// one installed adapter per process; installing another replaces it). The destructor
  /// uninstalls it.
  void install();
  static void uninstall();

  const std::vector<GeomState>& state() const { return state_; }
  /// The mesh of geom i as grft sees it (geom frame).
  const Surface& surface(std::size_t i) const { return evaluators_[i]->surface(); }
  const EvalOptions& options() const { return options_; }

 private:
  std::vector<std::unique_ptr<Evaluator>> evaluators_;
  std::vector<Evaluator::Workspace> workspaces_;
  std::vector<GeomState> state_;
  EvalOptions options_;
};

/// The compiled mesh of a mesh geom (geom frame) as a TriMesh.
TriMesh geom_mesh(const mjModel* m, int geom);

}  // namespace grft::mujoco
