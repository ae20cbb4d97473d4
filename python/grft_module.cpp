// Python bindings (pybind11): tables, meshes and primitives, the 3D evaluator with single and
// batched wrenches over NumPy arrays (read in place, results written into new arrays, the GIL
// released while the batch runs on all cores), and the 2D engine. docs/python.md.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <memory>
#include <string>

#include "grft/grft.hpp"
#include "grft/mesh/mesh_io.hpp"

namespace py = pybind11;
using namespace grft;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Checks a NumPy array's shape and says what was expected (Python sees a ValueError).
void require_shape(const CArray& a, std::initializer_list<py::ssize_t> shape, const char* name) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  std::size_t k = 0;
  std::string want = "(";
  for (py::ssize_t s : shape) {
    if (ok && s >= 0 && a.shape(static_cast<py::ssize_t>(k)) != s) ok = false;
    want += (k ? ", " : "") + (s < 0 ? std::string("n") : std::to_string(s));
    ++k;
  }
  want += shape.size() == 1 ? ",)" : ")";
  if (!ok) {
    std::string got = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(name) + ": expected an array of shape " + want + ", got " + got + ")");
  }
}

TriMesh mesh_from_arrays(const CArray& vertices, const py::array_t<long long, py::array::c_style | py::array::forcecast>& faces) {
  require_shape(vertices, {-1, 3}, "vertices");
  if (faces.ndim() != 2 || faces.shape(1) != 3) throw py::value_error("faces: expected an integer array of shape (m, 3)");
  TriMesh m;
  const auto V = vertices.unchecked<2>();
  const auto F = faces.unchecked<2>();
  for (py::ssize_t i = 0; i < V.shape(0); ++i) m.vertices.emplace_back(V(i, 0), V(i, 1), V(i, 2));
  for (py::ssize_t i = 0; i < F.shape(0); ++i) {
    std::array<int, 3> f{};
    for (int k = 0; k < 3; ++k) {
      const long long v = F(i, k);
      if (v < 0 || v >= V.shape(0))
        throw py::value_error("faces[" + std::to_string(i) + "] refers to vertex " + std::to_string(v) + "; there are " +
                              std::to_string(V.shape(0)) + " vertices");
      f[k] = static_cast<int>(v);
    }
    m.faces.push_back(f);
  }
  return m;
}

py::array_t<double> vertices_array(const TriMesh& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.vertices.size()), py::ssize_t(3)});
  auto A = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) A(static_cast<py::ssize_t>(i), k) = m.vertices[i][k];
  return a;
}

py::array_t<long long> faces_array(const TriMesh& m) {
  py::array_t<long long> a({static_cast<py::ssize_t>(m.faces.size()), py::ssize_t(3)});
  auto A = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) A(static_cast<py::ssize_t>(i), k) = m.faces[i][k];
  return a;
}

Medium3D make_medium(const std::string& model, const PlateTable* table, double zeta, double rft_density, double rft_mu,
                     double rft_mu_surface, double gravity) {
  if (model == "table") return PlateTable3D(table ? *table : WedgeModel().to_table(1.0));
  if (model == "li2013") return Li3D(Li2013(zeta));
  if (model == "rft3d") {
    Rft3D::Parameters p;
    p.bulk_density = rft_density;
    p.mu_internal = rft_mu;
    p.mu_surface = rft_mu_surface;
    p.gravity = gravity;
    return Rft3D(p);
  }
  throw py::value_error("model '" + model + "': expected 'table', 'li2013' or 'rft3d'");
}

py::dict wrench_dict(const Wrench3D& w) {
  py::dict d;
  d["F"] = py::array_t<double>(3, w.F.data());
  d["M"] = py::array_t<double>(3, w.M.data());
  d["point"] = py::array_t<double>(3, w.point.data());
  d["flags"] = w.flags;
  d["leading"] = w.leading;
  d["clipped"] = w.clipped;
  return d;
}

// A Python-side evaluator: the C++ Evaluator plus the options a call needs.
class PyEvaluator {
 public:
  PyEvaluator(const TriMesh& mesh, const Medium3D& medium, double lead_ramp)
      : mesh_(mesh), ev_(std::make_shared<const Surface>(mesh), medium), ws_(ev_.make_workspace()), ramp_(lead_ramp) {
    if (!(std::isfinite(lead_ramp) && lead_ramp >= 0.0 && lead_ramp < 1.0))
      throw py::value_error("lead_ramp must be in [0, 1) (a width in n.v/|v|; 0 is the law's own rule)");
  }

  py::dict evaluate(const CArray& R, const CArray& p, const CArray& v, const CArray& w, double surface_z) {
    const auto [X, V] = state(R, p, v, w);
    EvalOptions o;
    o.surface_z = surface_z;
    o.lead_ramp = ramp_;
    return wrench_dict(ev_.evaluate(X, V, o, ws_));
  }

  // Value and derivatives (wrench_jacobian, exact laws): 6 x 3 blocks with rows
  // (Fx, Fy, Fz, Mx, My, Mz), and 6 x 3n_vertices when vertices is true.
  py::dict jacobian(const CArray& R, const CArray& p, const CArray& v, const CArray& w, double surface_z,
                    bool vertices) {
    const auto [X, V] = state(R, p, v, w);
    EvalOptions o;
    o.surface_z = surface_z;
    o.lead_ramp = ramp_;
    WrenchJacobian3D J;
    {
      py::gil_scoped_release free;
      J = wrench_jacobian(mesh_, ev_.medium(), X, V, o, vertices);
    }
    py::dict d = wrench_dict(J.wrench);
    const auto block = [](const auto& b) {
      py::array_t<double> a({b.rows(), b.cols()});
      auto A = a.template mutable_unchecked<2>();
      for (Eigen::Index r = 0; r < b.rows(); ++r)
        for (Eigen::Index c = 0; c < b.cols(); ++c) A(r, c) = b(r, c);
      return a;
    };
    d["position"] = block(J.position);
    d["rotation"] = block(J.rotation);
    d["velocity"] = block(J.velocity);
    d["omega"] = block(J.omega);
    if (vertices) d["vertices"] = block(J.vertices);
    return d;
  }

  static std::pair<Pose, Twist> state(const CArray& R, const CArray& p, const CArray& v, const CArray& w) {
    require_shape(R, {3, 3}, "R");
    require_shape(p, {3}, "p");
    require_shape(v, {3}, "v");
    require_shape(w, {3}, "omega");
    Pose X;
    X.R_WB = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
    X.p_WB = Eigen::Map<const Vector3d>(p.data());
    Twist V;
    V.v_WB = Eigen::Map<const Vector3d>(v.data());
    V.w_WB = Eigen::Map<const Vector3d>(w.data());
    return {X, V};
  }

  // n states: R (n, 3, 3), p, v, omega (n, 3). Inputs are read in place (C-contiguous doubles;
  // anything else is converted once by NumPy); F, M (n, 3) and flags (n,) are new arrays
  // written by the worker threads with the GIL released.
  py::tuple evaluate_batch(const CArray& R, const CArray& p, const CArray& v, const CArray& w, double surface_z) {
    if (R.ndim() != 3) throw py::value_error("R: expected an array of shape (n, 3, 3)");
    const py::ssize_t n = R.shape(0);
    require_shape(R, {n, 3, 3}, "R");
    require_shape(p, {n, 3}, "p");
    require_shape(v, {n, 3}, "v");
    require_shape(w, {n, 3}, "omega");
    py::array_t<double> F({n, py::ssize_t(3)}), M({n, py::ssize_t(3)});
    py::array_t<std::uint32_t> flags(n);
    const double *Rd = R.data(), *pd = p.data(), *vd = v.data(), *wd = w.data();
    double *Fd = F.mutable_data(), *Md = M.mutable_data();
    std::uint32_t* fl = flags.mutable_data();
    EvalOptions o;
    o.surface_z = surface_z;
    o.lead_ramp = ramp_;
    {
      py::gil_scoped_release release;
      tbb::enumerable_thread_specific<Evaluator::Workspace> scratch([this] { return ev_.make_workspace(); });
      tbb::parallel_for(tbb::blocked_range<py::ssize_t>(0, n), [&](const tbb::blocked_range<py::ssize_t>& r) {
        Evaluator::Workspace& ws = scratch.local();
        for (py::ssize_t i = r.begin(); i != r.end(); ++i) {
          Pose X;
          X.R_WB = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Rd + 9 * i);
          X.p_WB = Eigen::Map<const Vector3d>(pd + 3 * i);
          Twist V;
          V.v_WB = Eigen::Map<const Vector3d>(vd + 3 * i);
          V.w_WB = Eigen::Map<const Vector3d>(wd + 3 * i);
          const Wrench3D res = ev_.evaluate(X, V, o, ws);
          for (int k = 0; k < 3; ++k) {
            Fd[3 * i + k] = res.F[k];
            Md[3 * i + k] = res.M[k];
          }
          fl[i] = res.flags;
        }
      });
    }
    return py::make_tuple(F, M, flags);
  }

  std::size_t elements() const { return ev_.surface().size(); }

 private:
  TriMesh mesh_;
  Evaluator ev_;
  Evaluator::Workspace ws_;
  double ramp_;  // EvalOptions::lead_ramp of every call
};

}  // namespace

PYBIND11_MODULE(grft, m) {
  m.doc() = "grft: granular resistive force theory (drag and lift in dry granular media)";
  m.attr("__version__") = GRFT_VERSION;
  // pybind11 tries translators last-registered first: the base class goes first.
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<DomainError>(m, "DomainError", PyExc_ValueError);
  py::register_exception<NumericalError>(m, "NumericalError", PyExc_ArithmeticError);

  py::class_<PlateTable>(m, "PlateTable", "Plate stresses sigma(alpha), tau(alpha) at a reference depth")
      .def_static("read_csv", &PlateTable::read_csv, py::arg("path"))
      .def_static("wedge", [] { return WedgeModel().to_table(1.0); },
                  "The paper's wedge model (default parameters) tabulated every degree")
      .def_property_readonly("depth", &PlateTable::depth)
      .def("sigma", [](const PlateTable& t, double a) { return t.sigma(a); }, py::arg("alpha_rad"))
      .def("tau", [](const PlateTable& t, double a) { return t.tau(a); }, py::arg("alpha_rad"));

  py::class_<TriMesh>(m, "TriMesh", "Triangle mesh (outward, counter-clockwise faces)")
      .def(py::init(&mesh_from_arrays), py::arg("vertices"), py::arg("faces"))
      .def_property_readonly("vertices", &vertices_array)
      .def_property_readonly("faces", &faces_array)
      .def("write_stl", [](const TriMesh& t, const std::string& path) { write_stl(t, path); }, py::arg("path"),
           "Write as binary STL (atomically)")
      .def("area", &TriMesh::area)
      .def("volume", &TriMesh::volume);

  py::module_ prim = m.def_submodule("primitives", "3D primitives (body frame: x forward, y along rods, z up)");
  prim.def("sphere", [](double r, int seg) { return primitives::sphere(r, seg, seg / 2 + 1); }, py::arg("radius"),
           py::arg("segments") = 64);
  prim.def("box", &primitives::box, py::arg("lx"), py::arg("ly"), py::arg("lz"), py::arg("cell"));
  prim.def("cylinder", [](double d, double l, int seg) { return primitives::cylinder(d, l, seg); },
           py::arg("diameter"), py::arg("length"), py::arg("segments") = 64);
  prim.def("half_cylinder", [](double d, double l, int seg, bool up) { return primitives::half_cylinder(d, l, seg, up); },
           py::arg("diameter"), py::arg("length"), py::arg("segments") = 64, py::arg("curved_side_up") = true);

  m.def("load_mesh", [](const std::string& path, double scale) {
        mesh::MeshLoadOptions o;
        o.scale = scale;
        return mesh::load_mesh(path, o);
      }, py::arg("path"), py::arg("scale") = 1.0, "Read and check an STL, OBJ, OFF or PLY file (CGAL repair)");

  py::class_<PyEvaluator>(m, "Evaluator", "The 3D hot path, built once for a body and a medium")
      .def(py::init([](const TriMesh& mesh, const std::string& model, const PlateTable* table, double zeta,
                       double rft_density, double rft_mu, double rft_mu_surface, double gravity, double lead_ramp) {
             return std::make_unique<PyEvaluator>(
                 mesh, make_medium(model, table, zeta, rft_density, rft_mu, rft_mu_surface, gravity), lead_ramp);
           }),
           py::arg("mesh"), py::arg("model") = "table", py::arg("table") = nullptr,
           py::arg("zeta") = Li2013::kZetaGlassBeads, py::arg("rft_density") = 1530.0, py::arg("rft_mu") = 0.36,
           py::arg("rft_mu_surface") = 0.27, py::arg("gravity") = 9.81, py::arg("lead_ramp") = 0.0)
      .def_property_readonly("elements", &PyEvaluator::elements)
      .def("evaluate", &PyEvaluator::evaluate, py::arg("R"), py::arg("p"), py::arg("v"),
           py::arg("omega") = CArray(3, std::array<double, 3>{0, 0, 0}.data()), py::arg("surface_z") = 0.0,
           "Wrench (dict: F, M about p, point, flags, leading, clipped) for one state")
      .def("jacobian", &PyEvaluator::jacobian, py::arg("R"), py::arg("p"), py::arg("v"),
           py::arg("omega") = CArray(3, std::array<double, 3>{0, 0, 0}.data()), py::arg("surface_z") = 0.0,
           py::arg("vertices") = true,
           "Wrench and its derivatives (exact laws; dict adds position, rotation, velocity, omega: 6 x 3, "
           "rows Fx..Mz; vertices: 6 x 3n). Rotation: R = exp([theta]x) R, theta about world axes.")
      .def("evaluate_batch", &PyEvaluator::evaluate_batch, py::arg("R"), py::arg("p"), py::arg("v"), py::arg("omega"),
           py::arg("surface_z") = 0.0, "(F, M, flags) for n states, on all cores, GIL released");

  m.def("force_2d", [](const std::string& shape, double size, double depth, double length, const PlateTable* table,
                       int resolution) {
        CrossSection cs = shape == "cylinder" ? CrossSection::cylinder(size)
                          : shape == "square" ? CrossSection::square(size)
                          : shape == "half-cylinder" ? CrossSection::half_cylinder(size)
                          : throw py::value_error("shape '" + shape + "': expected cylinder, square or half-cylinder");
        const Medium2D med = table ? Medium2D(*table) : Medium2D(WedgeModel().to_table(1.0));
        const Wrench2D w = integrate(med, cs.discretise(resolution), Placement2D{depth, length});
        return py::make_tuple(w.Fx, w.Fz, w.My);
      }, py::arg("shape"), py::arg("size"), py::arg("depth"), py::arg("length"), py::arg("table") = nullptr,
      py::arg("resolution") = 256, "(Fx, Fz, My) on a long rod, 2D engine (motion +x, surface z = 0)");
}
