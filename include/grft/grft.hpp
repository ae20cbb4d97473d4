#pragma once
/// \file grft.hpp
/// Umbrella header for grft::core. (grft::mesh headers live under grft/mesh/.)
#include "grft/angles.hpp"
#include "grft/error.hpp"
#include "grft/integrate2d.hpp"
#include "grft/io.hpp"
#include "grft/li2013.hpp"
#include "grft/medium.hpp"
#include "grft/plate_table.hpp"
#include "grft/reference2d.hpp"
#include "grft/section.hpp"
#include "grft/wedge_model.hpp"
