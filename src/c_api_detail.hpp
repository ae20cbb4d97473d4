#pragma once
// What the C API's two libraries share: libgrft_c (c_api.cpp, grft::core only) and
// libgrft_c_mesh (c_api_mesh.cpp, grft_evaluator_from_file through grft::mesh and CGAL).
#include <functional>

#include "grft/body/trimesh.hpp"
#include "grft/grft_c.h"

namespace grft::c_detail {

/// A handle for mesh m under the caller's medium (the front layer's checks). Throws.
grft_evaluator* make_evaluator(const TriMesh& m, const grft_medium_params* medium);

/// make(), or NULL with the thread's grft_last_error() set to what it threw.
grft_evaluator* guarded(const std::function<grft_evaluator*()>& make);

}  // namespace grft::c_detail
