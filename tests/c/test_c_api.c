/* The C API used from C: a box dragged through the medium. Prints "N passed, N failed". */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grft/grft_c.h"

static int passed = 0, failed = 0;
#define CHECK(c)                                              \
  do {                                                        \
    if (c) ++passed;                                          \
    else {                                                    \
      ++failed;                                               \
      fprintf(stderr, "%s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #c); \
    }                                                         \
  } while (0)

int main(void) {
  /* 4 cm cube, 12 outward triangles */
  const double h = 0.02;
  const double V[] = {-h, -h, -h, h, -h, -h, h, h, -h, -h, h, -h, -h, -h, h, h, -h, h, h, h, h, -h, h, h};
  const int F[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  grft_medium_params mp;
  grft_medium_params_default(&mp);
  grft_evaluator* ev = grft_evaluator_from_arrays(V, 8, F, 12, &mp);
  CHECK(ev != NULL);
  CHECK(grft_evaluator_elements(ev) == 12);
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[3] = {0, 0, -0.1}, v[3] = {0.1, 0, 0}, w[3] = {0, 0, 0};
  grft_wrench out;
  CHECK(grft_evaluate(ev, I, p, v, w, 0.0, &out) == 0);
  CHECK(out.force[0] < 0); /* drag against the motion */
  CHECK(out.leading == 2); /* only the front face, two triangles */
  /* A horizontal shift changes no force. */
  const double p2[3] = {3.0, -2.0, -0.1};
  grft_wrench out2;
  CHECK(grft_evaluate(ev, I, p2, v, w, 0.0, &out2) == 0);
  CHECK(fabs(out2.force[0] - out.force[0]) <= 1e-12 * fabs(out.force[0]));
  CHECK(fabs(out2.force[2] - out.force[2]) <= 1e-12 * fabs(out.force[0]));
  /* A NaN gives a status bit, not a crash. */
  const double bad[3] = {NAN, 0, 0};
  CHECK(grft_evaluate(ev, I, p, bad, w, 0.0, &out2) == GRFT_NONFINITE_INPUT);
  CHECK(grft_evaluate(ev, NULL, p, v, w, 0.0, &out2) == -1);
  grft_evaluator_free(ev);
  /* Gravity is a medium parameter: the 3D-RFT's xi_n, hence every stress, is linear in g. */
  grft_medium_params rp;
  grft_medium_params_default(&rp);
  CHECK(rp.gravity == 9.81);
  rp.model = GRFT_MODEL_RFT3D;
  grft_evaluator* e1 = grft_evaluator_from_arrays(V, 8, F, 12, &rp);
  rp.gravity = 3.71;
  grft_evaluator* e2 = grft_evaluator_from_arrays(V, 8, F, 12, &rp);
  CHECK(e1 != NULL && e2 != NULL);
  grft_wrench g1, g2;
  CHECK(grft_evaluate(e1, I, p, v, w, 0.0, &g1) == 0);
  CHECK(grft_evaluate(e2, I, p, v, w, 0.0, &g2) == 0);
  CHECK(fabs(g2.force[0] - g1.force[0] * 3.71 / 9.81) <= 1e-12 * fabs(g1.force[0]));
  CHECK(fabs(g2.force[2] - g1.force[2] * 3.71 / 9.81) <= 1e-12 * fabs(g1.force[0]));
  grft_evaluator_free(e1);
  grft_evaluator_free(e2);
  rp.gravity = 0.0;
  CHECK(grft_evaluator_from_arrays(V, 8, F, 12, &rp) == NULL);
  CHECK(strstr(grft_last_error(), "gravity") != NULL);
  /* The primitives: the box with one cell per face is the 12-triangle cube above (the same
   * surface, so the same force to rounding); a sphere's drag is against the motion and its
   * lift symmetric in y. Bad sizes come back as NULL with the reason. */
  grft_evaluator* box = grft_evaluator_box(2 * h, 2 * h, 2 * h, 2 * h, &mp);
  grft_evaluator* cube = grft_evaluator_from_arrays(V, 8, F, 12, &mp);
  CHECK(box != NULL && cube != NULL);
  CHECK(grft_evaluator_elements(box) == 12);
  grft_wrench wb, wc;
  CHECK(grft_evaluate(box, I, p, v, w, 0.0, &wb) == 0);
  CHECK(grft_evaluate(cube, I, p, v, w, 0.0, &wc) == 0);
  CHECK(fabs(wb.force[0] - wc.force[0]) <= 1e-12 * fabs(wc.force[0]));
  CHECK(fabs(wb.force[2] - wc.force[2]) <= 1e-12 * fabs(wc.force[0]));
  grft_evaluator* sph = grft_evaluator_sphere(0.02, 32, &mp);
  grft_evaluator* cyl = grft_evaluator_cylinder(0.0254, 0.1, 32, &mp);
  const double tri[] = {-0.01, -0.01, 0.01, -0.01, 0.0, 0.01}; /* a wedge pointing up, x-z */
  grft_evaluator* ext = grft_evaluator_extrude(tri, 3, 0.05, &mp);
  CHECK(sph != NULL && cyl != NULL && ext != NULL);
  grft_wrench ws_, wy, we;
  CHECK(grft_evaluate(sph, I, p, v, w, 0.0, &ws_) == 0);
  CHECK(grft_evaluate(cyl, I, p, v, w, 0.0, &wy) == 0);
  CHECK(grft_evaluate(ext, I, p, v, w, 0.0, &we) == 0);
  CHECK(ws_.force[0] < 0 && wy.force[0] < 0 && we.force[0] < 0);
  CHECK(fabs(ws_.force[1]) <= 1e-12 * fabs(ws_.force[0]));
  CHECK(grft_evaluator_sphere(-1.0, 32, &mp) == NULL);
  CHECK(strstr(grft_last_error(), "radius") != NULL);
  CHECK(grft_evaluator_extrude(tri, 2, 0.05, &mp) == NULL);
  /* Options: the torque about another point moves by (p - q) x F; the speed floor and the
   * leading ramp reach the evaluator; counts and flags come back in the wrench. */
  grft_options op;
  grft_options_default(&op);
  CHECK(op.speed_floor == 1e-9 && op.lead_ramp == 0.0 && op.use_moment_point == 0 && op.underside_weight == 0.0);
  grft_wrench a0, a1;
  CHECK(grft_evaluate_ex(sph, I, p, v, w, &op, &a0) == 0);
  op.use_moment_point = 1;
  op.moment_point[0] = 0.1;
  op.moment_point[1] = 0.0;
  op.moment_point[2] = 0.2;
  CHECK(grft_evaluate_ex(sph, I, p, v, w, &op, &a1) == 0);
  {
    const double d[3] = {p[0] - 0.1, p[1] - 0.0, p[2] - 0.2}; /* p - q */
    const double m1[3] = {a0.torque[0] + d[1] * a0.force[2] - d[2] * a0.force[1],
                          a0.torque[1] + d[2] * a0.force[0] - d[0] * a0.force[2],
                          a0.torque[2] + d[0] * a0.force[1] - d[1] * a0.force[0]};
    const double scale = fabs(a0.force[0]) * 0.3;
    for (int k = 0; k < 3; ++k) CHECK(fabs(a1.torque[k] - m1[k]) <= 1e-12 * scale);
    CHECK(a1.point[0] == 0.1 && a1.point[2] == 0.2);
  }
  CHECK(a0.leading > 0 && a0.flags == 0 && a0.outside_model == 0);
  grft_options_default(&op);
  op.speed_floor = 1.0; /* above the body's speed: nothing moves fast enough */
  CHECK(grft_evaluate_ex(sph, I, p, v, w, &op, &a1) == GRFT_SPEED_BELOW_FLOOR);
  CHECK(a1.force[0] == 0.0);
  grft_options_default(&op);
  op.lead_ramp = 2.0;
  CHECK(grft_evaluate_ex(sph, I, p, v, w, &op, &a1) == GRFT_BAD_OPTION);
  /* The underside weight reaches the evaluator. Reference: a sphere pressed straight down
   * (Li 2013, which covers vertical motion) leads with faces that all look down, so its wrench
   * is exactly 0.9 times the plain one (1e-12: summation rounding); Li's own default (0) is the
   * plain sum. Outside (0, 1] (0 aside) it is a bad option. */
  {
    grft_medium_params li = mp;
    li.model = GRFT_MODEL_LI2013;
    grft_evaluator* lsph = grft_evaluator_sphere(0.02, 32, &li);
    CHECK(lsph != NULL);
    const double pdown[3] = {0, 0, -0.05}, vdown[3] = {0, 0, -0.1};
    grft_wrench d1, d9;
    grft_options_default(&op);
    CHECK(grft_evaluate_ex(lsph, I, pdown, vdown, w, &op, &d1) == 0);
    op.underside_weight = 0.9;
    CHECK(grft_evaluate_ex(lsph, I, pdown, vdown, w, &op, &d9) == 0);
    CHECK(d1.leading > 0 && d9.leading == d1.leading);
    for (int k = 0; k < 3; ++k) CHECK(fabs(d9.force[k] - 0.9 * d1.force[k]) <= 1e-12 * fabs(d1.force[2]));
    op.underside_weight = 1.0;
    CHECK(grft_evaluate_ex(lsph, I, pdown, vdown, w, &op, &d9) == 0);
    for (int k = 0; k < 3; ++k) CHECK(d9.force[k] == d1.force[k]);
    op.underside_weight = -0.5;
    CHECK(grft_evaluate_ex(lsph, I, pdown, vdown, w, &op, &d9) == GRFT_BAD_OPTION);
    CHECK(d9.force[2] == 0.0);
    grft_evaluator_free(lsph);
  }
  /* The table moved vertically: flagged, counted, no force from the outside elements. */
  const double down[3] = {0, 0, -0.1};
  CHECK(grft_evaluate_ex(sph, I, p, down, w, NULL, &a1) == GRFT_OUTSIDE_MODEL);
  CHECK(a1.outside_model > 0 && a1.outside_model == a1.leading && a1.force[2] == 0.0);
  /* The batch: each state as a single call gives it, bit for bit; per-state surface heights. */
  {
    enum { N = 5 };
    double Rb[9 * N], pb[3 * N], vb[3 * N], wbb[3 * N], zs[N];
    grft_wrench ob[N], one;
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < 9; ++k) Rb[9 * i + k] = I[k];
      pb[3 * i] = 0.01 * i, pb[3 * i + 1] = 0.0, pb[3 * i + 2] = -0.01 - 0.005 * i;
      vb[3 * i] = 0.1, vb[3 * i + 1] = 0.01 * i, vb[3 * i + 2] = 0.0;
      wbb[3 * i] = 0.0, wbb[3 * i + 1] = 2.0 * i, wbb[3 * i + 2] = 0.0;
      zs[i] = 0.002 * i;
    }
    grft_options_default(&op);
    CHECK(grft_evaluate_batch(sph, N, Rb, pb, vb, wbb, zs, &op, ob) == 0);
    for (int i = 0; i < N; ++i) {
      op.surface_z = zs[i];
      const int st = grft_evaluate_ex(sph, Rb + 9 * i, pb + 3 * i, vb + 3 * i, wbb + 3 * i, &op, &one);
      CHECK(st == (int)ob[i].flags);
      for (int k = 0; k < 3; ++k) CHECK(ob[i].force[k] == one.force[k] && ob[i].torque[k] == one.torque[k]);
    }
    CHECK(grft_evaluate_batch(sph, N, NULL, pb, vb, wbb, zs, &op, ob) == -1);
  }
  /* The Jacobian: its value is the evaluator's wrench (the 3D-RFT, whose kernel is exact to
   * rounding), and d/dv matches central differences of grft_evaluate (step 1e-7 m/s; truncation
   * and rounding well below 1e-5 of the largest entry). */
  {
    grft_medium_params rp;
    grft_medium_params_default(&rp);
    rp.model = GRFT_MODEL_RFT3D;
    grft_evaluator* js = grft_evaluator_sphere(0.02, 16, &rp);
    CHECK(js != NULL);
    const double pj[3] = {0, 0, -0.005}, vj[3] = {0.1, 0.02, -0.03};
    double val[6], dv[18];
    CHECK(grft_jacobian(js, I, pj, vj, w, NULL, val, NULL, NULL, dv, NULL) == 0);
    grft_wrench e0, ep, em;
    CHECK(grft_evaluate_ex(js, I, pj, vj, w, NULL, &e0) == 0);
    for (int k = 0; k < 3; ++k) CHECK(fabs(val[k] - e0.force[k]) <= 1e-9 * fabs(e0.force[0]));
    double big = 0.0, worst = 0.0;
    for (int c = 0; c < 3; ++c) {
      double a[3] = {vj[0], vj[1], vj[2]}, b[3] = {vj[0], vj[1], vj[2]};
      a[c] += 1e-7;
      b[c] -= 1e-7;
      grft_evaluate_ex(js, I, pj, a, w, NULL, &ep);
      grft_evaluate_ex(js, I, pj, b, w, NULL, &em);
      for (int r = 0; r < 3; ++r) {
        const double fd = (ep.force[r] - em.force[r]) / 2e-7;
        big = fabs(fd) > big ? fabs(fd) : big;
        worst = fabs(fd - dv[3 * r + c]) > worst ? fabs(fd - dv[3 * r + c]) : worst;
      }
    }
    CHECK(big > 0.0 && worst <= 1e-5 * big);
    CHECK(grft_jacobian(js, NULL, pj, vj, w, NULL, val, NULL, NULL, dv, NULL) == -1);
    grft_evaluator_free(js);
  }
  grft_evaluator_free(box);
  grft_evaluator_free(cube);
  grft_evaluator_free(sph);
  grft_evaluator_free(cyl);
  grft_evaluator_free(ext);
  /* Errors come back as NULL plus a message. */
  const int badF[] = {0, 1, 99};
  CHECK(grft_evaluator_from_arrays(V, 8, badF, 1, &mp) == NULL);
  CHECK(strstr(grft_last_error(), "vertex 99") != NULL);
  mp.model = 7;
  CHECK(grft_evaluator_from_arrays(V, 8, F, 12, &mp) == NULL);
  CHECK(strstr(grft_last_error(), "unknown model") != NULL);
  CHECK(grft_evaluator_from_file("/nonexistent.stl", 1.0, NULL) == NULL);
  CHECK(strstr(grft_last_error(), "cannot open") != NULL);
  grft_medium_params_default(&mp);
  /* Arrays are checked as a body (issue 16, defect 11): the cube wound inward (each face's last
   * two indices swapped) is refused, naming it; without its last two faces it is open: refused,
   * or accepted with GRFT_ALLOW_OPEN and flagged in every result. */
  int inward[36];
  for (int k = 0; k < 12; ++k) {
    inward[3 * k] = F[3 * k];
    inward[3 * k + 1] = F[3 * k + 2];
    inward[3 * k + 2] = F[3 * k + 1];
  }
  CHECK(grft_evaluator_from_arrays(V, 8, inward, 12, &mp) == NULL);
  CHECK(strstr(grft_last_error(), "wound inward") != NULL);
  CHECK(grft_evaluator_from_arrays(V, 8, F, 10, &mp) == NULL);
  CHECK(strstr(grft_last_error(), "open: 1 hole") != NULL);
  CHECK(grft_evaluator_from_arrays_ex(V, 8, F, 10, &mp, 4) == NULL);
  CHECK(strstr(grft_last_error(), "unknown bits 4") != NULL);
  grft_evaluator* open = grft_evaluator_from_arrays_ex(V, 8, F, 10, &mp, GRFT_ALLOW_OPEN);
  CHECK(open != NULL);
  if (open) {
    grft_wrench ow;
    const int st = grft_evaluate(open, I, p, v, w, 0.0, &ow);
    CHECK(st >= 0 && (st & GRFT_OPEN_SURFACE) != 0);
    double val[6];
    const int sj = grft_jacobian(open, I, p, v, w, NULL, val, NULL, NULL, NULL, NULL);
    CHECK(sj >= 0 && (sj & GRFT_OPEN_SURFACE) != 0);
    grft_evaluator_free(open);
  }
  grft_evaluator* whole = grft_evaluator_from_arrays(V, 8, F, 12, &mp);
  CHECK(whole != NULL);
  if (whole) {
    CHECK((grft_evaluate(whole, I, p, v, w, 0.0, &out) & GRFT_OPEN_SURFACE) == 0);
    grft_evaluator_free(whole);
  }
  /* A generic table (any direction of motion) from its file: the box pushed straight down is
   * pushed up, dragged it feels drag; moving the other way the mirror image (F_x flips, F_z
   * stays; the cube is mirror-symmetric) to rounding. Without a file, or with a plate table's
   * file, no evaluator and the reason. */
  grft_medium_params gp;
  grft_medium_params_default(&gp);
  gp.model = GRFT_MODEL_GENERIC;
  gp.table_csv = GRFT_SOURCE_DIR "/data/tables/generic_glass_ding2011.csv";
  grft_evaluator* gen = grft_evaluator_from_arrays(V, 8, F, 12, &gp);
  CHECK(gen != NULL);
  if (gen) {
    const double down[3] = {0, 0, -0.1}, back[3] = {-0.1, 0, 0};
    grft_wrench gd, gf, gb;
    CHECK(grft_evaluate(gen, I, p, down, w, 0.0, &gd) == 0);
    CHECK(gd.force[2] > 0);
    CHECK(grft_evaluate(gen, I, p, v, w, 0.0, &gf) == 0);
    CHECK(gf.force[0] < 0);
    CHECK(grft_evaluate(gen, I, p, back, w, 0.0, &gb) == 0);
    CHECK(fabs(gb.force[0] + gf.force[0]) <= 1e-12 * fabs(gf.force[0]));
    CHECK(fabs(gb.force[2] - gf.force[2]) <= 1e-12 * fabs(gf.force[0]));
    /* The DEM table's whole plate takes its own underside weight, 0.85 (the model-error
     * benchmark's choice for this law), with the options' default 0: pushed straight down, the
     * faces that lead all look down, so the wrench is 0.85 times the plain sum asked as 1. */
    grft_options go;
    grft_options_default(&go);
    grft_wrench g0, g1;
    CHECK(grft_evaluate_ex(gen, I, p, down, w, &go, &g0) == 0);
    go.underside_weight = 1.0;
    CHECK(grft_evaluate_ex(gen, I, p, down, w, &go, &g1) == 0);
    CHECK(g1.force[2] > 0 && fabs(g0.force[2] - 0.85 * g1.force[2]) <= 1e-12 * g1.force[2]);
    CHECK(gd.force[2] == g0.force[2]); /* grft_evaluate uses the defaults */
    grft_evaluator_free(gen);
  }
  gp.table_csv = NULL;
  CHECK(grft_evaluator_from_arrays(V, 8, F, 12, &gp) == NULL);
  CHECK(strstr(grft_last_error(), "table_csv") != NULL);
  gp.table_csv = GRFT_SOURCE_DIR "/data/tables/dem_glass_ding2011.csv";
  CHECK(grft_evaluator_from_arrays(V, 8, F, 12, &gp) == NULL);
  CHECK(strstr(grft_last_error(), "beta_deg") != NULL);
  {
    /* Versioned structs: a struct not started from its _default function (struct_size 0), one
     * below the first version, or one from a newer header than the library is refused with a
     * message, never read as something else: GRFT_BAD_OPTION and a zero wrench about the body
     * origin from the evaluators, -1 from the Jacobian, NULL from the constructors. */
    grft_medium_params dm;
    grft_medium_params_default(&dm);
    CHECK(dm.struct_size == sizeof(grft_medium_params));
    grft_evaluator* box = grft_evaluator_box(0.04, 0.04, 0.04, 0.01, &dm);
    CHECK(box != NULL);
    grft_options ok, zero, small, big;
    grft_options_default(&ok);
    CHECK(ok.struct_size == sizeof(grft_options));
    memset(&zero, 0, sizeof zero);
    small = ok;
    small.struct_size = sizeof(grft_options) - sizeof(double);
    big = ok;
    big.struct_size = sizeof(grft_options) + 8;
    grft_wrench good, bad;
    CHECK(grft_evaluate_ex(box, I, p, v, w, &ok, &good) == 0);
    CHECK(good.force[0] < 0);
    const grft_options* refused[3] = {&zero, &small, &big};
    const char* why[3] = {"struct_size is 0", "below the first version", "newer grft_c.h"};
    for (int k = 0; k < 3; ++k) {
      memset(&bad, 0x7f, sizeof bad);
      CHECK(grft_evaluate_ex(box, I, p, v, w, refused[k], &bad) == GRFT_BAD_OPTION);
      CHECK(bad.flags == GRFT_BAD_OPTION);
      CHECK(bad.force[0] == 0 && bad.force[1] == 0 && bad.force[2] == 0 && bad.torque[1] == 0);
      CHECK(bad.point[2] == p[2]);
      CHECK(strstr(grft_last_error(), why[k]) != NULL);
      grft_wrench batch[2];
      const double Rs[18] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0, 1};
      const double ps[6] = {0, 0, -0.1, 0, 0, -0.05}, vs[6] = {0.1, 0, 0, 0.1, 0, 0}, ws[6] = {0, 0, 0, 0, 0, 0};
      CHECK(grft_evaluate_batch(box, 2, Rs, ps, vs, ws, NULL, refused[k], batch) == 0);
      CHECK(batch[0].flags == GRFT_BAD_OPTION && batch[1].flags == GRFT_BAD_OPTION);
      CHECK(batch[0].force[0] == 0 && batch[1].force[0] == 0);
      double val[6];
      CHECK(grft_jacobian(box, I, p, v, w, refused[k], val, NULL, NULL, NULL, NULL) == -1);
      CHECK(strstr(grft_last_error(), why[k]) != NULL);
    }
    /* The same refusals for the medium's struct, from every constructor kind. */
    grft_medium_params mzero, mbig;
    memset(&mzero, 0, sizeof mzero);
    mbig = dm;
    mbig.struct_size = sizeof(grft_medium_params) + 8;
    CHECK(grft_evaluator_box(0.04, 0.04, 0.04, 0.01, &mzero) == NULL);
    CHECK(strstr(grft_last_error(), "grft_medium_params.struct_size is 0") != NULL);
    CHECK(grft_evaluator_from_arrays(V, 8, F, 12, &mbig) == NULL);
    CHECK(strstr(grft_last_error(), "newer grft_c.h") != NULL);
    mbig.struct_size = offsetof(grft_medium_params, tension) - sizeof(double);
    CHECK(grft_evaluator_sphere(0.02, 16, &mbig) == NULL);
    CHECK(strstr(grft_last_error(), "grft_medium_params.struct_size") != NULL &&
          strstr(grft_last_error(), "below the first version") != NULL);
    /* NULL still means the defaults, bit for bit. */
    grft_wrench viaNull;
    CHECK(grft_evaluate_ex(box, I, p, v, w, NULL, &viaNull) == 0);
    CHECK(viaNull.force[0] == good.force[0] && viaNull.force[2] == good.force[2]);
    grft_evaluator_free(box);
  }
  printf("%d passed, %d failed\n", passed, failed);
  return failed != 0;
}
