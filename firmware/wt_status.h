/*
 * wt_status.h — the control core's one error convention.
 *
 * Every firmware function that can fail returns a wt_status. WT_OK is zero;
 * every failure is a distinct positive code, so `if (st != WT_OK)` is the test
 * and a switch on the code is exhaustive. Functions never signal failure by
 * returning NaN, and never leave an output half-written without saying so in
 * their header (outputs are either fully written or documented as "best so far").
 *
 * The HAL layer below uses negative errno instead (see hal/hal.h); the core
 * converts at its boundary and counts.
 *
 * Complexity: wt_status_str is O(1), no allocation, returns a static string.
 */
#ifndef WT_STATUS_H
#define WT_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    WT_OK = 0,
    WT_E_ARG,           /* an argument is out of its documented range or NULL */
    WT_E_NONFINITE,     /* an input contains NaN or Inf */
    WT_E_SINGULAR,      /* a linear system is singular (or numerically so) */
    WT_E_MAXITER,       /* an iteration hit its cap without converging */
    WT_E_UNREACHABLE,   /* the target is outside the reachable set */
    WT_E_LIMIT,         /* the answer violates a joint limit */
    WT_E_NOT_CONVERGED, /* a corrector/projection did not converge */
    WT_E_NO_INTERSECTION, /* two surfaces do not meet (near the start point) */
    WT_E_RANGE,         /* a value would overflow its representation */
    WT_E_STATE,         /* the call is not allowed in the current state */
    WT_E_CAPACITY,      /* a caller-provided buffer (table) is too small */
    WT_STATUS_COUNT
} wt_status;

/* Short lowercase name ("ok", "singular", ...). Unknown codes give "unknown". */
const char *wt_status_str(wt_status st);

#ifdef __cplusplus
}
#endif
#endif
