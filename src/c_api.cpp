#include "grft/grft_c.h"

#include <memory>
#include <new>
#include <string>

#include "grft/error.hpp"
#include "grft/evaluator.hpp"
#include "grft/mesh/mesh_io.hpp"
#include "grft/wedge_model.hpp"

struct grft_evaluator {
  grft::Evaluator ev;
  grft::Evaluator::Workspace ws;
  grft_evaluator(std::shared_ptr<const grft::Surface> s, grft::Medium3D m) : ev(std::move(s), std::move(m)), ws(ev.make_workspace()) {}
};

namespace {
thread_local std::string g_error;

grft::Medium3D medium_of(const grft_medium_params* p) {
  grft_medium_params d;
  grft_medium_params_default(&d);
  if (!p) p = &d;
  switch (p->model) {
    case GRFT_MODEL_TABLE:
      return grft::PlateTable3D(p->table_csv ? grft::PlateTable::read_csv(p->table_csv) : grft::WedgeModel().to_table(1.0));
    case GRFT_MODEL_LI2013:
      return grft::Li3D(grft::Li2013(p->zeta));
    case GRFT_MODEL_RFT3D: {
      grft::Rft3D::Parameters q;
      q.bulk_density = p->rft_density;
      q.mu_internal = p->rft_mu;
      q.mu_surface = p->rft_mu_surface;
      q.gravity = p->gravity;
      return grft::Rft3D(q);
    }
    default:
      throw grft::InputError("unknown model " + std::to_string(p->model) + "; expected 0 (table), 1 (li2013) or 2 (rft3d)");
  }
}

template <class F>
grft_evaluator* guarded(F&& make) {
  try {
    g_error.clear();
    return make();
  } catch (const std::exception& e) {
    g_error = e.what();
  } catch (...) {
    g_error = "unknown error";
  }
  return nullptr;
}
}  // namespace

extern "C" {

void grft_medium_params_default(grft_medium_params* p) {
  if (!p) return;
  p->model = GRFT_MODEL_TABLE;
  p->table_csv = nullptr;
  p->zeta = grft::Li2013::kZetaGlassBeads;
  const grft::Rft3D::Parameters q;
  p->rft_density = q.bulk_density;
  p->rft_mu = q.mu_internal;
  p->rft_mu_surface = q.mu_surface;
  p->gravity = q.gravity;
}

grft_evaluator* grft_evaluator_from_arrays(const double* vertices, size_t nv, const int* faces, size_t nf,
                                           const grft_medium_params* medium) {
  return guarded([&] {
    if (!vertices || !faces) throw grft::InputError("vertices and faces must not be NULL");
    grft::TriMesh m;
    for (size_t i = 0; i < nv; ++i) m.vertices.emplace_back(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
    for (size_t f = 0; f < nf; ++f) m.faces.push_back({faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]});
    return new grft_evaluator(std::make_shared<const grft::Surface>(m), medium_of(medium));
  });
}

grft_evaluator* grft_evaluator_from_file(const char* path, double scale, const grft_medium_params* medium) {
  return guarded([&] {
    if (!path) throw grft::InputError("path must not be NULL");
    grft::mesh::MeshLoadOptions o;
    o.scale = scale;
    return new grft_evaluator(std::make_shared<const grft::Surface>(grft::mesh::load_mesh(path, o)), medium_of(medium));
  });
}

void grft_evaluator_free(grft_evaluator* ev) { delete ev; }

size_t grft_evaluator_elements(const grft_evaluator* ev) { return ev ? ev->ev.surface().size() : 0; }

int grft_evaluate(grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                  double surface_z, grft_wrench* out) {
  if (!ev || !R || !p || !v || !w || !out) {
    g_error = "grft_evaluate: a NULL argument";
    return -1;
  }
  grft::Pose X;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.R_WB(r, c) = R[3 * r + c];
  X.p_WB = Eigen::Vector3d(p[0], p[1], p[2]);
  grft::Twist V;
  V.v_WB = Eigen::Vector3d(v[0], v[1], v[2]);
  V.w_WB = Eigen::Vector3d(w[0], w[1], w[2]);
  grft::EvalOptions o;
  o.surface_z = surface_z;
  const grft::Wrench3D r = ev->ev.evaluate(X, V, o, ev->ws);
  for (int k = 0; k < 3; ++k) {
    out->force[k] = r.F[k];
    out->torque[k] = r.M[k];
    out->point[k] = r.point[k];
  }
  out->leading = r.leading;
  out->clipped = r.clipped;
  return static_cast<int>(r.flags);
}

const char* grft_last_error(void) { return g_error.c_str(); }

}  // extern "C"
