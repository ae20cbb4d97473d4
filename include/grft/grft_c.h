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

/* GRFT_MODEL_GENERIC: a generic table (alpha_x, alpha_z of any direction of motion, grft dem
 * generic-sweep) read from table_csv, its whole-plate columns, in 3D by Treers' decomposition. */
enum grft_model { GRFT_MODEL_TABLE = 0, GRFT_MODEL_LI2013 = 1, GRFT_MODEL_RFT3D = 2, GRFT_MODEL_GENERIC = 3 };

/* Status bits returned by grft_evaluate (0 = ok); they match grft::EvalFlags. What the wrench
 * holds when one is set:
 *   GRFT_NONFINITE_INPUT, GRFT_BAD_ROTATION, GRFT_OVERFLOW: zero.
 *   GRFT_OUTSIDE_MODEL (the plate table only, which covers horizontal motion): the force of the
 *     elements moving within 0.57 degrees of the horizontal (|v_z| <= 1e-2 |v|); the steeper
 *     ones feel nothing, so a body pressed straight down gets a zero wrench, never a plausible
 *     one. Use GRFT_MODEL_LI2013, GRFT_MODEL_RFT3D or GRFT_MODEL_GENERIC for such motion.
 *   GRFT_SPEED_BELOW_FLOOR: the elements (nearly) at rest feel nothing; the rest is summed.
 *   GRFT_OPEN_SURFACE: the body has holes (accepted with GRFT_ALLOW_OPEN); the wrench is that of
 *     its faces as oriented. */
enum grft_status {
  GRFT_NONFINITE_INPUT = 1,
  GRFT_OUTSIDE_MODEL = 2,
  GRFT_SPEED_BELOW_FLOOR = 4,
  GRFT_BAD_ROTATION = 8,
  GRFT_OVERFLOW = 16,
  GRFT_BAD_OPTION = 32,
  GRFT_OPEN_SURFACE = 64
};

/* Versioned structs: grft_medium_params and grft_options begin with struct_size, which their
 * _default function sets to the size this header gives them. The library reads a field only if
 * the caller's struct_size covers it, so a caller built against an older header (without the
 * fields added since) gets the defaults for those; a struct_size of 0 (a struct not started
 * from its _default function), below the first version's, or above this library's (a newer
 * header than the library) is refused with a message (grft_last_error). Start every struct
 * from its _default function and change what you need. */
typedef struct grft_medium_params {
  size_t struct_size;      /* sizeof(grft_medium_params), set by grft_medium_params_default */
  int model;               /* enum grft_model */
  const char* table_csv;   /* GRFT_MODEL_TABLE: plate table file, or NULL for the paper's wedge model;
                              GRFT_MODEL_GENERIC: the generic table file (required) */
  double zeta;             /* GRFT_MODEL_LI2013: medium scale (N/m^3); Li's default tension rule
                              (grft::TensionRule::clipped, docs/model.md) applies */
  double rft_density;      /* GRFT_MODEL_RFT3D: bulk density (kg/m^3) */
  double rft_mu;           /* GRFT_MODEL_RFT3D: internal friction */
  double rft_mu_surface;   /* GRFT_MODEL_RFT3D: surface friction cap */
  double gravity;          /* GRFT_MODEL_RFT3D: g (m/s^2) in xi_n = rho_c g (...); 9.81 by default */
  /* Added in the second version (a caller built before them gets the defaults): */
  int tension;             /* GRFT_MODEL_LI2013: enum grft_tension; GRFT_TENSION_CLIPPED by default */
  const char* model_name;  /* NULL (default): model and table_csv say the law. Else the law by the
                              command's name (`grft force --model`): "wedge", "table", "li2013",
                              "rft3d", "generic:FILE", "generic-leading:FILE", a table FILE.csv, a
                              shipped table by its name under data/ ("tables/dem_glass_ding2011.csv");
                              model is then not read. */
  /* Added in the third version: */
  double finite_body_scale; /* every law but rft3d: the stresses times this factor, a finite-body
                              correction of laws measured in the plane-strain slab (grft's DEM
                              tables); 1 (default): none. docs/model_error.md */
} grft_medium_params;

/* Li 2013's rule where the law pulls a face outward: its outward normal part removed (clipped,
 * the default, docs/model_error.md), or the law as published (allowed). */
enum grft_tension { GRFT_TENSION_CLIPPED = 0, GRFT_TENSION_ALLOWED = 1 };

/* A field changed from its default for a law that does not read it (gravity with li2013, zeta
 * with a table, table_csv with rft3d, a tension rule with anything but li2013) is refused: the
 * constructor returns NULL and grft_last_error() names the field and the law, with the same
 * words as the command and Python (the front layer, grft/front/model.hpp). */

typedef struct grft_wrench {
  double force[3];    /* N, world */
  double torque[3];   /* N m, about point */
  double point[3];    /* the torque point: the body origin, or grft_options.moment_point */
  int leading;        /* leading, submerged elements */
  int clipped;        /* elements cut by the free surface */
  int outside_model;  /* leading elements the model does not cover (the table moved vertically) */
  unsigned flags;     /* the status bits, as returned */
} grft_wrench;

/* Per-call options (grft::EvalOptions). Start from grft_options_default. A bad struct_size
 * makes grft_evaluate_ex return GRFT_BAD_OPTION with a zero wrench (each state's flags in
 * grft_evaluate_batch; -1 from grft_jacobian), and grft_last_error says why. */
typedef struct grft_options {
  size_t struct_size;      /* sizeof(grft_options), set by grft_options_default */
  double surface_z;        /* height of the free surface (m); default 0 */
  int use_moment_point;    /* 0: torque about the body origin; 1: about moment_point */
  double moment_point[3];  /* world point for the torque (m) */
  double speed_floor;      /* elements at or below this speed (m/s) feel nothing; default 1e-9 */
  double lead_ramp;        /* width of the leading ramp in n.v/|v|, [0, 1); 0 (default): the law's rule */
  double underside_weight; /* fraction of its force a leading face looking down keeps, (0, 1]; 1: the plain
                              sum; 0 (default): the law's own, 0.85 for a DEM generic table's whole plate
                              and 1 for the others (grft::EvalOptions::underside_weight) */
} grft_options;

typedef struct grft_evaluator grft_evaluator;

/* Defaults: the wedge table, zeta = 3.3e5 N/m^3, rho_c = 1530, mu = 0.36, mu_surface = 0.27,
 * gravity = 9.81, tension clipped, no model_name, finite_body_scale 1. Start from these and change what you need:
 * fields added later get defaults. */
void grft_medium_params_default(grft_medium_params* p);

/* From a triangle mesh: vertices (nv x 3, row-major, m, body frame), faces (nf x 3, 0-based).
 * The mesh is checked as a body, as grft::Surface does: finite vertices within 1e6 m, indices in
 * range, closed (no holes, no edge with more than two faces), consistently wound, outward
 * (positive signed volume). A failed check returns NULL and grft_last_error() says what and
 * where. Pieces inside another closed piece (inner shells, cavities) are left out: they never
 * touch the medium. */
grft_evaluator* grft_evaluator_from_arrays(const double* vertices, size_t nv, const int* faces, size_t nf,
                                           const grft_medium_params* medium);
/* What grft_evaluator_from_arrays_ex may accept beyond a closed body. */
enum grft_accept {
  GRFT_ALLOW_OPEN = 1 /* pieces with holes, as wound; every result then carries GRFT_OPEN_SURFACE */
};
/* As grft_evaluator_from_arrays, with accept a combination of enum grft_accept bits (0: none). */
grft_evaluator* grft_evaluator_from_arrays_ex(const double* vertices, size_t nv, const int* faces, size_t nf,
                                              const grft_medium_params* medium, unsigned accept);
/* From an STL/OBJ/OFF/PLY file (checked and repaired as `grft mesh check` does); scale 1e-3 for mm. */
grft_evaluator* grft_evaluator_from_file(const char* path, double scale, const grft_medium_params* medium);
void grft_evaluator_free(grft_evaluator* ev);
size_t grft_evaluator_elements(const grft_evaluator* ev);

/* R: body-to-world rotation (3x3 row-major); p: body origin; v, w: linear and angular velocity
 * (world). Returns the status bits (>= 0), or -1 for a NULL argument. */
int grft_evaluate(grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                  double surface_z, grft_wrench* out);

void grft_options_default(grft_options* o);

/* Primitives (body frame, m): a UV sphere of radius r centred at the origin (segments around,
 * segments / 2 + 1 rings); a box centred at the origin with cells of about `cell` on its faces;
 * a cylinder (rod) along y, centre at the origin, with end caps; the extrusion along y (length,
 * centred) of a simple polygon in the x-z plane given by n vertices xz (2n doubles, x then z,
 * counter-clockwise or clockwise). NULL plus grft_last_error() on bad sizes. */
grft_evaluator* grft_evaluator_sphere(double radius, int segments, const grft_medium_params* medium);
grft_evaluator* grft_evaluator_box(double lx, double ly, double lz, double cell, const grft_medium_params* medium);
grft_evaluator* grft_evaluator_cylinder(double diameter, double length, int segments,
                                        const grft_medium_params* medium);
grft_evaluator* grft_evaluator_extrude(const double* xz, size_t n, double length, const grft_medium_params* medium);

/* grft_evaluate with options (NULL: the defaults). Returns the status bits (>= 0), or -1 for a
 * NULL argument. Allocates nothing. */
int grft_evaluate_ex(grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                     const grft_options* options, grft_wrench* out);

/* n states at once, on all cores: R (n x 9), p, v, w (n x 3 each), row-major; surface_z (n), or
 * NULL for options->surface_z in every state; out (n). Returns 0 (each out[i].flags holds that
 * state's bits), or -1 for a NULL argument. Safe to call from several threads on one handle
 * (it does not use the handle's workspace); it allocates per-thread workspaces. */
int grft_evaluate_batch(const grft_evaluator* ev, size_t n, const double* R, const double* p, const double* v,
                        const double* w, const double* surface_z, const grft_options* options, grft_wrench* out);

/* The wrench and its derivatives (grft::Evaluator::jacobian: the evaluation's own arithmetic,
 * so value is grft_evaluate's and the blocks are its derivatives): value (6: F, M), and 6 x 3
 * row-major blocks d(F, M)/d(position), d/d(rotation: R -> exp([theta]x) R, a small rotation
 * theta about world-frame axes through the body origin, p held fixed), d/d(v), d/d(w); any
 * block pointer may be NULL. Allocates nothing; costs some 10 to 35 evaluations
 * (docs/performance.md). Returns the status bits, or -1 for a NULL argument or a failure
 * (grft_last_error). */
int grft_jacobian(const grft_evaluator* ev, const double R[9], const double p[3], const double v[3], const double w[3],
                  const grft_options* options, double value[6], double d_position[18], double d_rotation[18],
                  double d_velocity[18], double d_omega[18]);

/* The last error message of this thread ("" if none). */
const char* grft_last_error(void);

#ifdef __cplusplus
}
#endif

#endif /* GRFT_C_H */
