// grft_evaluator_from_file: the one C entry point that reads mesh files, through grft::mesh
// (CGAL's repair). It lives in libgrft_c_mesh, so that libgrft_c needs no CGAL, GMP or MPFR.
#include "c_api_detail.hpp"
#include "grft/error.hpp"
#include "grft/mesh/mesh_io.hpp"

extern "C" grft_evaluator* grft_evaluator_from_file(const char* path, double scale, const grft_medium_params* medium) {
  return grft::c_detail::guarded([&] {
    if (!path) throw grft::InputError("path must not be NULL");
    grft::mesh::MeshLoadOptions o;
    o.scale = scale;
    return grft::c_detail::make_evaluator(grft::mesh::load_mesh(path, o), medium);
  });
}
