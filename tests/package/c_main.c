/* A C program against an installed grft, compiled and linked through pkg-config (grft-c: no
 * CGAL, GMP or MPFR). A sphere under the wedge model, by the enum and by the command's name:
 * the same force, bit for bit; drag resists the motion and the wedge model lifts a sphere. */
#include <stdio.h>

#include "grft/grft_c.h"

int main(void) {
  grft_medium_params a, b;
  grft_medium_params_default(&a);
  grft_medium_params_default(&b);
  b.model_name = "wedge";
  grft_evaluator* ea = grft_evaluator_sphere(0.02, 32, &a);
  grft_evaluator* eb = grft_evaluator_sphere(0.02, 32, &b);
  if (!ea || !eb) {
    fprintf(stderr, "c consumer: %s\n", grft_last_error());
    return 1;
  }
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, p[3] = {0, 0, -0.05}, v[3] = {0.1, 0, 0}, w[3] = {0, 0, 0};
  grft_wrench fa, fb;
  if (grft_evaluate(ea, R, p, v, w, 0.0, &fa) != 0 || grft_evaluate(eb, R, p, v, w, 0.0, &fb) != 0) return 2;
  grft_evaluator_free(ea);
  grft_evaluator_free(eb);
  if (fa.force[0] != fb.force[0] || fa.force[2] != fb.force[2]) return 3;
  if (!(fa.force[0] < 0 && fa.force[2] > 0)) return 4;
  /* A law's parameter given to another law is refused, in the front layer's words. */
  b.gravity = 1.62;
  if (grft_evaluator_sphere(0.02, 16, &b) != NULL) return 5;
  printf("c consumer: F = (%g, %g, %g) N; %s\n", fa.force[0], fa.force[1], fa.force[2], grft_last_error());
  return 0;
}
