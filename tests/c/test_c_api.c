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
  /* Errors come back as NULL plus a message. */
  const int badF[] = {0, 1, 99};
  CHECK(grft_evaluator_from_arrays(V, 8, badF, 1, &mp) == NULL);
  CHECK(strstr(grft_last_error(), "vertex 99") != NULL);
  mp.model = 7;
  CHECK(grft_evaluator_from_arrays(V, 8, F, 12, &mp) == NULL);
  CHECK(strstr(grft_last_error(), "unknown model") != NULL);
  CHECK(grft_evaluator_from_file("/nonexistent.stl", 1.0, NULL) == NULL);
  CHECK(strstr(grft_last_error(), "cannot open") != NULL);
  printf("%d passed, %d failed\n", passed, failed);
  return failed != 0;
}
