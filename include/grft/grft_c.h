/* grft_c.h: a plain C interface to the real-time evaluator, for controllers not written in C++.
 *
 * One grft_evaluator owns an immutable surface, a medium and one workspace: use a handle from
 * one thread at a time (create one per thread for parallel use). grft_evaluate allocates
 * nothing and never throws. Functions that can fail return NULL or a negative number and leave
 * a message for grft_last_error() (thread-local). SI units; z up; the free surface is
 * z = surface_z. */
#ifndef GRFT_C_H
#define GRFT_C_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum grft_model { GRFT_MODEL_TABLE = 0, GRFT_MODEL_LI2013 = 1, GRFT_MODEL_RFT3D = 2 };

/* Status bits returned by grft_evaluate (0 = ok); they match grft::EvalFlags. What the wrench
 * holds when one is set:
 *   GRFT_NONFINITE_INPUT, GRFT_BAD_ROTATION, GRFT_OVERFLOW: zero.
 *   GRFT_OUTSIDE_MODEL (the plate table only, which covers horizontal motion): the force of the
 *     elements moving within 0.57 degrees of the horizontal (|v_z| <= 1e-2 |v|); the steeper
 *     ones feel nothing, so a body pressed straight down gets a zero wrench, never a plausible
 *     one. Use GRFT_MODEL_LI2013 or GRFT_MODEL_RFT3D for such motion.
 *   GRFT_SPEED_BELOW_FLOOR: the elements (nearly) at rest feel nothing; the rest is summed. */
enum grft_status {
  GRFT_NONFINITE_INPUT = 1,
  GRFT_OUTSIDE_MODEL = 2,
  GRFT_SPEED_BELOW_FLOOR = 4,
  GRFT_BAD_ROTATION = 8,
  GRFT_OVERFLOW = 16,
  GRFT_BAD_OPTION = 32
};

typedef struct grft_medium_params {
  int model;               /* enum grft_model */
  const char* table_csv;   /* GRFT_MODEL_TABLE: plate table file, or NULL for the paper's wedge model */
  double zeta;             /* GRFT_MODEL_LI2013: medium scale (N/m^3) */
  double rft_density;      /* GRFT_MODEL_RFT3D: bulk density (kg/m^3) */
  double rft_mu;           /* GRFT_MODEL_RFT3D: internal friction */
  double rft_mu_surface;   /* GRFT_MODEL_RFT3D: surface friction cap */
  double gravity;          /* GRFT_MODEL_RFT3D: g (m/s^2) in xi_n = rho_c g (...); 9.81 by default */
} grft_medium_params;

typedef struct grft_wrench {
  double force[3];   /* N, world */
  double torque[3];  /* N m, about point */
  double point[3];   /* the body origin */
  int leading;       /* leading, submerged elements */
  int clipped;       /* elements cut by the free surface */
} grft_wrench;

typedef struct grft_evaluator grft_evaluator;

/* Defaults: the wedge table, zeta = 3.3e5 N/m^3, rho_c = 1530, mu = 0.36, mu_surface = 0.27,
 * gravity = 9.81. Start from these and change what you need: fields added later get defaults. */
void grft_medium_params_default(grft_medium_params* p);

/* From a triangle mesh: vertices (nv x 3, row-major, m, body frame), faces (nf x 3, 0-based). */
grft_evaluator* grft_evaluator_from_arrays(const double* vertices, size_t nv, const int* faces, size_t nf,
                                           const grft_medium_params* medium);
/* From an STL/OBJ/OFF/PLY file (checked and repaired as `grft mesh check` does); scale 1e-3 for mm. */
grft_evaluator* grft_evaluator_from_file(const char* path, double scale, const grft_medium_params* medium);
void grft_evaluator_free(grft_evaluator* ev);
size_t grft_evaluator_elements(const grft_evaluator* ev);

/* R: body-to-world rotation (3x3 row-major); p: body origin; v, w: linear and angular velocity
 * (world). Returns the status bits (>= 0), or -1 for a NULL argument. */
int grft_evaluate(grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                  double surface_z, grft_wrench* out);

/* The last error message of this thread ("" if none). */
const char* grft_last_error(void);

#ifdef __cplusplus
}
#endif

#endif /* GRFT_C_H */
