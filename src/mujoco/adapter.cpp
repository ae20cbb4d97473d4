#include "grft/mujoco/adapter.hpp"

#include <cmath>

#include "grft/error.hpp"

namespace grft::mujoco {

namespace {
Adapter* g_active = nullptr;
void passive_trampoline(const mjModel* m, mjData* d) {
  if (g_active) g_active->apply(m, d);
}
}  // namespace

TriMesh geom_mesh(const mjModel* m, int g) {
  require(g >= 0 && g < m->ngeom, "geom id " + std::to_string(g) + " is out of range");
  require(m->geom_type[g] == mjGEOM_MESH, "geom " + std::to_string(g) + " is not a mesh geom");
  const int id = m->geom_dataid[g];
  require(id >= 0 && id < m->nmesh, "geom " + std::to_string(g) + " has no mesh");
  TriMesh t;
  const int v0 = m->mesh_vertadr[id], nv = m->mesh_vertnum[id], f0 = m->mesh_faceadr[id], nf = m->mesh_facenum[id];
  for (int i = 0; i < nv; ++i) {
    const float* p = m->mesh_vert + 3 * (v0 + i);
    t.vertices.emplace_back(p[0], p[1], p[2]);
  }
  for (int j = 0; j < nf; ++j) {
    const int* f = m->mesh_face + 3 * (f0 + j);
    require(f[0] >= 0 && f[0] < nv && f[1] >= 0 && f[1] < nv && f[2] >= 0 && f[2] < nv,
            "mesh of geom " + std::to_string(g) + ": face " + std::to_string(j) + " indexes a missing vertex");
    t.faces.push_back({f[0], f[1], f[2]});
  }
  return t;
}

Adapter::Adapter(const mjModel* m, std::vector<GeomSpec> geoms, EvalOptions options) : options_(options) {
  require(m != nullptr, "Adapter: no model");
  require(!geoms.empty(), "Adapter: no geoms given");
  for (auto& spec : geoms) {
    const int g = mj_name2id(m, mjOBJ_GEOM, spec.geom.c_str());
    require(g >= 0, "Adapter: the model has no geom named '" + spec.geom + "'");
    require(m->geom_type[g] == mjGEOM_MESH, "Adapter: geom '" + spec.geom + "' is not of type mesh");
    const TriMesh mesh = geom_mesh(m, g);
    const double vol = mesh.volume();
    require(vol > 0, "Adapter: the mesh of geom '" + spec.geom + "' encloses volume " + std::to_string(vol) +
                         " m^3; a closed, outward mesh is expected");
    evaluators_.push_back(std::make_unique<Evaluator>(std::make_shared<const Surface>(mesh), std::move(spec.medium)));
    workspaces_.push_back(evaluators_.back()->make_workspace());
    GeomState s;
    s.geom = g;
    s.body = m->geom_bodyid[g];
    state_.push_back(s);
  }
}

Adapter::~Adapter() {
  if (g_active == this) uninstall();
}

void Adapter::install() {
  g_active = this;
  mjcb_passive = passive_trampoline;
}

void Adapter::uninstall() {
  g_active = nullptr;
  mjcb_passive = nullptr;
}

void Adapter::apply(const mjModel* m, mjData* d) noexcept {
  for (std::size_t i = 0; i < state_.size(); ++i) {
    GeomState& s = state_[i];
    const int g = s.geom;
    // geom_xmat is row-major.
    for (int r = 0; r < 3; ++r) {
      s.pose.p_WB[r] = d->geom_xpos[3 * g + r];
      for (int c = 0; c < 3; ++c) s.pose.R_WB(r, c) = d->geom_xmat[9 * g + 3 * r + c];
    }
    mjtNum vel[6];
    mj_objectVelocity(m, d, mjOBJ_GEOM, g, vel, 0);  // [angular; linear] at the geom origin, world axes
    s.twist.w_WB = Eigen::Vector3d(vel[0], vel[1], vel[2]);
    s.twist.v_WB = Eigen::Vector3d(vel[3], vel[4], vel[5]);
    s.wrench = evaluators_[i]->evaluate(s.pose, s.twist, options_, workspaces_[i]);
    if (s.wrench.flags & (kNonFiniteInput | kBadRotation | kOverflow)) continue;
    mjtNum f[3] = {s.wrench.F.x(), s.wrench.F.y(), s.wrench.F.z()};
    mjtNum t[3] = {s.wrench.M.x(), s.wrench.M.y(), s.wrench.M.z()};
    mjtNum p[3] = {s.wrench.point.x(), s.wrench.point.y(), s.wrench.point.z()};
    mj_applyFT(m, d, f, t, p, s.body, d->qfrc_passive);
  }
}

}  // namespace grft::mujoco
