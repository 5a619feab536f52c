/* Ridges C ABI: plain C types only, for ctypes and other foreign callers.
 * No function throws or aborts; failures return a non-zero status and leave a message that
 * ridges_last_error() returns (per thread). */
#ifndef RIDGES_RIDGES_H
#define RIDGES_RIDGES_H

#include <stddef.h>

#if defined(_WIN32)
#define RIDGES_API __declspec(dllexport)
#else
#define RIDGES_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a function or struct of this header changes. */
#define RIDGES_ABI_VERSION 1

enum ridges_status { RIDGES_OK = 0, RIDGES_ERROR = 1 };
enum ridges_interior { RIDGES_INTERIOR_DEFAULT = 0, RIDGES_INTERIOR_BELOW = 1, RIDGES_INTERIOR_ABOVE = 2 };

RIDGES_API int ridges_abi_version(void);
RIDGES_API const char* ridges_version_string(void);
/* The message of the calling thread's last failure ("" if none). Valid until its next call. */
RIDGES_API const char* ridges_last_error(void);

/* Values ridges_probe_polynomial writes per point, in this order. */
#define RIDGES_PROBE_STRIDE 27
/* position[3] normal[3] k1 k2 t1[3] t2[3] phi1 phi2 P1 P2 b[4] c[5] */

/* Projects each of `count` points (xyz, 3 doubles each) onto polynomial(x,y,z) = iso on the box
 * (xmin xmax ymin ymax zmin zmax) and writes RIDGES_PROBE_STRIDE doubles per point to `out`.
 * Fails as a whole (and writes nothing) if any point does not project. */
RIDGES_API int ridges_probe_polynomial(const char* polynomial, const double box[6], double iso,
                                       int interior, const double* points, size_t count,
                                       double* out);

#ifdef __cplusplus
}
#endif

#endif
