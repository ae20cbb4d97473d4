#pragma once
/// Statistics of tables, for every front end (the command's `grft table convert` and
/// `coarsen-check`, Python's PlateTable.resampled and GenericTable.held_out): a plate table
/// resampled on a regular grid, and how well a generic table interpolates measured points it
/// does not hold, in units of their standard errors.
#include <string>
#include <vector>

#include "grft/media/generic_table.hpp"
#include "grft/media/plate_table.hpp"

namespace grft {

/// The plate table's interpolant (Steffen) sampled every step_deg degrees over [0, 180] (a
/// divisor of 180), without error columns; its metadata records the resampling. InputError for
/// a step that does not divide 180.
PlateTable resampled(const PlateTable& t, double step_deg);

/// |interpolated - measured| / (the point's standard error), per component (alpha_x, alpha_z)
/// over the points: its root mean square, its largest (and where, in which component), and how
/// many components are beyond 1. Components with no error (0) count as 0.
struct HeldOutScore {
  double rms = 0, worst = 0;
  std::size_t points = 0, above = 0;
  GenericRow at{};        ///< the point of the largest
  std::string component;  ///< "alpha_x" or "alpha_z" ("" if every ratio is 0)
};
HeldOutScore held_out_score(const GenericTable& t, const std::vector<GenericRow>& points);

/// The interpolants a table's grid admits: tensor always, crease on a uniform grid of one step.
std::vector<GenericInterpolant> admitted_interpolants(const GenericTable& t);

/// A generic table kept at every every-th node in beta and in gamma (the coarse grid must still
/// span [-90, 90]: every divides both interval counts), tensor interpolant, and the independent
/// nodes it dropped (independent_node), to be scored with held_out_score.
struct Coarsened {
  GenericTable coarse;
  std::vector<GenericRow> dropped;
};
Coarsened coarsened(const GenericTable& t, int every);

/// The points that are not nodes of t (independent ones, each counted once): another run's
/// measurements to hold out against t. InputError if there are none.
std::vector<GenericRow> points_off_grid(const GenericTable& t, const std::vector<GenericRow>& points,
                                        const std::string& what = "the points");

}  // namespace grft
