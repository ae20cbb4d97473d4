#pragma once
/// \file body/vtk.hpp
/// ParaView output: the body's surface in the world frame with per-element data, as a legacy
/// VTK POLYDATA file (ASCII), written atomically.
#include <string>

#include "grft/body/evaluator.hpp"

namespace grft {

/// Writes the evaluator's surface at pose X with cell data from the last evaluate() into ws:
/// `force` (N), `stress` (force / element area, Pa), `normal`, `depth` (m, at the centroid)
/// and `active` (1 where the element carried force). ws must store elements
/// (make_workspace(true)); throws InputError otherwise, Error if the file cannot be written.
void write_vtk(const std::string& path, const Evaluator& ev, const Pose& X, const Evaluator::Workspace& ws,
               double surface_z = 0.0);

/// The same per-element data as CSV, one row per element in input order (the mesh's faces
/// without the dropped ones): element, centroid, outward normal (world), area (m^2), depth
/// (m), active, force (N). The rows' forces add up to the wrench's force. Same refusals.
void write_elements_csv(const std::string& path, const Evaluator& ev, const Pose& X, const Evaluator::Workspace& ws,
                        double surface_z = 0.0);

}  // namespace grft
