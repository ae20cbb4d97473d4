#pragma once
/// \file grft.hpp
/// Umbrella header for grft::core. (grft::mesh headers live under grft/mesh/.)
#include "grft/adaptive2d.hpp"
#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/evaluator.hpp"
#include "grft/integrate2d.hpp"
#include "grft/io.hpp"
#include "grft/li2013.hpp"
#include "grft/medium.hpp"
#include "grft/medium3d.hpp"
#include "grft/plate_table.hpp"
#include "grft/reference2d.hpp"
#include "grft/section.hpp"
#include "grft/surface.hpp"
#include "grft/trimesh.hpp"
#include "grft/wedge_model.hpp"
#include "grft/vtk.hpp"
