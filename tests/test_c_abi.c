/* The C ABI, compiled as C: a header that only C++ accepts would fail here. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ridges/ridges.h"

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

int main(void) {
  CHECK(ridges_abi_version() == RIDGES_ABI_VERSION);
  CHECK(strlen(ridges_version_string()) > 0);

  const double box[6] = {-3, 3, -3, 3, -3, 3};
  const double points[6] = {0.1, 0.2, 2.5, -1.0, 1.0, 0.5};
  double out[2 * RIDGES_PROBE_STRIDE];
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, RIDGES_INTERIOR_DEFAULT, points, 2,
                                out) == RIDGES_OK);
  for (int i = 0; i < 2; ++i) {
    const double* row = out + i * RIDGES_PROBE_STRIDE;
    CHECK(fabs(sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]) - 2.0) < 1e-12);
    CHECK(fabs(row[6] - 0.5) < 1e-12 && fabs(row[7] - 0.5) < 1e-12);
  }
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, RIDGES_INTERIOR_ABOVE, points, 1, out) ==
        RIDGES_OK);
  CHECK(fabs(out[6] + 0.5) < 1e-12);

  /* Bad input: an error status and a message, never a crash. */
  CHECK(ridges_probe_polynomial("x^2+*y", box, 0.0, 0, points, 1, out) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "column 5") != NULL);
  const double flat[6] = {-3, 3, 1, 1, -3, 3};
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", flat, 0.0, 0, points, 1, out) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "zero or negative size") != NULL);
  CHECK(ridges_probe_polynomial(NULL, box, 0.0, 0, points, 1, out) == RIDGES_ERROR);
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, 7, points, 1, out) == RIDGES_ERROR);
  const double center[3] = {0, 0, 0};
  CHECK(ridges_probe_polynomial("x^2+y^2+z^2-4", box, 0.0, 0, center, 1, out) == RIDGES_ERROR);
  CHECK(strstr(ridges_last_error(), "point 0") != NULL);

  if (failures == 0) printf("c abi: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
