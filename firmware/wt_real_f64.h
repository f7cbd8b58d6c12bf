/*
 * wt_real_f64.h — instantiate a numeric template (a *_impl.inc file) in single
 * precision. Include this, then the template, from a *_f64.c file. Nothing
 * else should include it.
 *
 * WT_REAL   the scalar type            WT_SFX(n)  n##_f64 (public names)
 * WT_C(x)   a literal of that type     WT_EPS     machine epsilon
 * WT_SIN … math functions of that precision (no double promotion).
 */
#ifndef WT_REAL_INSTANCE
#define WT_REAL_INSTANCE 64
#include <float.h>
#include <math.h>
#define WT_REAL double
#define WT_SFX(n) n##_f64
#define WT_C(x) (x)
#define WT_EPS DBL_EPSILON
#define WT_SIN sin
#define WT_COS cos
#define WT_TAN tan
#define WT_ATAN2 atan2
#define WT_ACOS acos
#define WT_ASIN asin
#define WT_SINCOS(x, s, c) wt_sincos_f64((x), (s), (c)) /* wt_linalg.h */
#define WT_SQRT sqrt
#define WT_FABS fabs
#define WT_FMAX fmax
#define WT_FMIN fmin
#define WT_EXP exp
#define WT_ISFINITE(x) isfinite(x)
#else
#error "one numeric instance per translation unit"
#endif
