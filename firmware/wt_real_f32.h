/*
 * wt_real_f32.h — instantiate a numeric template (a *_impl.inc file) in single
 * precision. Include this, then the template, from a *_f32.c file. Nothing
 * else should include it.
 *
 * WT_REAL   the scalar type            WT_SFX(n)  n##_f32 (public names)
 * WT_C(x)   a literal of that type     WT_EPS     machine epsilon
 * WT_SIN … math functions of that precision (no double promotion).
 */
#ifndef WT_REAL_INSTANCE
#define WT_REAL_INSTANCE 32
#include <float.h>
#include <math.h>
#define WT_REAL float
#define WT_SFX(n) n##_f32
#define WT_C(x) (x##f)
#define WT_EPS FLT_EPSILON
#define WT_SIN sinf
#define WT_COS cosf
#define WT_TAN tanf
#define WT_ATAN2 atan2f
#define WT_ACOS acosf
#define WT_ASIN asinf
#define WT_SINCOS(x, s, c) wt_sincos_f32_inline((x), (s), (c)) /* wt_linalg.h */
#define WT_SQRT sqrtf
#define WT_FABS fabsf
#define WT_FMAX fmaxf
#define WT_FMIN fminf
#define WT_EXP expf
#define WT_ISFINITE(x) isfinite(x)
#else
#error "one numeric instance per translation unit"
#endif
