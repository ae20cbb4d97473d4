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

/// The grft geoms a model declares in its XML: one custom text field per geom, named
/// "grft:GEOM", whose data is the law as key=value words, the front layer's keywords
/// (grft/front/model.hpp; the command's model names, shipped tables by name):
///   <custom><text name="grft:foot" data="model=generic:tables/generic_glass_ding2011.csv"/></custom>
///   <custom><text name="grft:leg" data="model=li2013 zeta=3e5 tension=allowed"/></custom>
/// Keys: model, table, zeta, tension, rft_density, rft_mu, rft_mu_surface, gravity,
/// finite_body_scale. Throws
/// InputError (naming the field) for an unknown key, a word without '=', a geom the model does
/// not have, or a law the front layer refuses. Empty if the model declares none.
std::vector<GeomSpec> geoms_from_model(const mjModel* m);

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
  /// The geoms and laws the model's XML declares (geoms_from_model); InputError if none.
  explicit Adapter(const mjModel* m, EvalOptions options = {});
  ~Adapter();
  Adapter(const Adapter&) = delete;
  Adapter& operator=(const Adapter&) = delete;

  /// Evaluates every geom at d's current kinematics (positions and velocities must be computed:
  /// inside mjcb_passive they are) and adds the wrenches to d->qfrc_passive. No allocation,
  /// no exception (a state grft flags, e.g. a non-finite pose, contributes nothing and keeps
  /// its flags in state()). m must be the model the adapter was built for.
  void apply(const mjModel* m, mjData* d) noexcept;

  /// Registers this adapter for the model it was built for, through MuJoCo's one global
  /// mjcb_passive. The callback grft installs acts per model: a model with no adapter gets no
  /// grft force; and it chains: a callback installed before grft's first adapter still runs,
  /// for every model, before grft's forces are added. Installing a second adapter for the same
  /// model replaces the first. Thread-safe against other install and uninstall calls.
  void install();
  /// Removes this adapter (the destructor does too); the last one out restores the callback
  /// that was there before grft.
  void detach();
  /// Removes every adapter, and restores the callback that was there before grft.
  static void uninstall();

  const mjModel* model() const { return model_; }
  const std::vector<GeomState>& state() const { return state_; }
  /// The mesh of geom i as grft sees it (geom frame).
  const Surface& surface(std::size_t i) const { return evaluators_[i]->surface(); }
  const EvalOptions& options() const { return options_; }

 private:
  const mjModel* model_ = nullptr;
  std::vector<std::unique_ptr<Evaluator>> evaluators_;
  std::vector<Evaluator::Workspace> workspaces_;
  std::vector<GeomState> state_;
  EvalOptions options_;
};

/// The compiled mesh of a mesh geom (geom frame) as a TriMesh.
TriMesh geom_mesh(const mjModel* m, int geom);

}  // namespace grft::mujoco
