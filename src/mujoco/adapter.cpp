#include "grft/mujoco/adapter.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include "grft/error.hpp"
#include "grft/front/model.hpp"
#include "grft/io.hpp"

namespace grft::mujoco {

namespace {

// The adapters installed, by model, and the callback that was there before grft's. MuJoCo has
// one global mjcb_passive: grft's trampoline runs the earlier callback, then the adapter of
// the model being stepped, if any. The registry is read under a lock (one uncontended lock per
// step) so that install and uninstall may run while other threads step.
std::mutex g_lock;
std::vector<Adapter*> g_adapters;
mjfGeneric g_previous = nullptr;
bool g_installed = false;

void passive_trampoline(const mjModel* m, mjData* d) {
  mjfGeneric previous;
  Adapter* mine = nullptr;
  {
    std::lock_guard<std::mutex> hold(g_lock);
    previous = g_previous;
    for (Adapter* a : g_adapters)
      if (a->model() == m) mine = a;
  }
  if (previous) previous(m, d);
  if (mine) mine->apply(m, d);
}

// Called with g_lock held.
void restore_if_empty() {
  if (!g_adapters.empty() || !g_installed) return;
  if (mjcb_passive == passive_trampoline) mjcb_passive = g_previous;
  g_previous = nullptr;
  g_installed = false;
}

}  // namespace

std::vector<GeomSpec> geoms_from_model(const mjModel* m) {
  require(m != nullptr, "geoms_from_model: no model");
  std::vector<GeomSpec> out;
  const std::string prefix = "grft:";
  for (int i = 0; i < m->ntext; ++i) {
    const std::string name = m->names + m->name_textadr[i];
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string geom = name.substr(prefix.size());
    const std::string where = "custom text '" + name + "'";
    require(mj_name2id(m, mjOBJ_GEOM, geom.c_str()) >= 0, where + ": the model has no geom named '" + geom + "'");
    ModelSpec s;
    s.spelling = Spelling::keyword;
    s.model.clear();
    std::istringstream words(m->text_data + m->text_adr[i]);
    std::string w;
    while (words >> w) {
      const auto eq = w.find('=');
      require(eq != std::string::npos && eq > 0 && eq + 1 < w.size(),
              where + ": '" + w + "' is not key=value (expected e.g. model=li2013 zeta=3.3e5)");
      const std::string key = w.substr(0, eq), value = w.substr(eq + 1);
      const auto number = [&]() {
        double x = 0;
        require(parse_double(value, x), where + ": " + key + "=" + value + " is not a number");
        return x;
      };
      if (key == "model") s.model = value;
      else if (key == "table") s.table = value;
      else if (key == "tension") s.tension = value;
      else if (key == "zeta") s.zeta = number();
      else if (key == "rft_density") s.rft_density = number();
      else if (key == "rft_mu") s.rft_mu = number();
      else if (key == "rft_mu_surface") s.rft_mu_surface = number();
      else if (key == "gravity") s.gravity = number();
      else if (key == "finite_body_scale") s.finite_body_scale = number();
      else
        throw InputError(where + ": unknown key '" + key +
                         "'; expected model, table, zeta, tension, rft_density, rft_mu, rft_mu_surface, gravity or "
                         "finite_body_scale");
    }
    require(!s.model.empty(), where + ": no model=...; expected e.g. model=generic:tables/generic_glass_ding2011.csv");
    try {
      out.push_back({geom, medium_3d(s)});
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  return out;
}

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

Adapter::Adapter(const mjModel* m, EvalOptions options) : Adapter(m, [m] {
      auto g = geoms_from_model(m);
      require(!g.empty(), "Adapter: the model declares no grft geoms (custom text fields named grft:GEOM, "
                          "e.g. <text name=\"grft:foot\" data=\"model=li2013\"/>)");
      return g;
    }(), options) {}

Adapter::Adapter(const mjModel* m, std::vector<GeomSpec> geoms, EvalOptions options) : model_(m), options_(options) {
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

Adapter::~Adapter() { detach(); }

void Adapter::install() {
  std::lock_guard<std::mutex> hold(g_lock);
  g_adapters.erase(std::remove_if(g_adapters.begin(), g_adapters.end(),
                                  [&](Adapter* a) { return a == this || a->model() == model_; }),
                   g_adapters.end());
  g_adapters.push_back(this);
  if (!g_installed) {
    g_previous = mjcb_passive == passive_trampoline ? nullptr : mjcb_passive;
    mjcb_passive = passive_trampoline;
    g_installed = true;
  }
}

void Adapter::detach() {
  std::lock_guard<std::mutex> hold(g_lock);
  g_adapters.erase(std::remove(g_adapters.begin(), g_adapters.end(), this), g_adapters.end());
  restore_if_empty();
}

void Adapter::uninstall() {
  std::lock_guard<std::mutex> hold(g_lock);
  g_adapters.clear();
  restore_if_empty();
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
