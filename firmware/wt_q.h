/*
 * wt_q.h — fixed-point (Q-format) arithmetic for the integer-only control path
 * (Cortex-M3 without FPU; also runs on the M4F and the host), CMSIS-DSP style.
 *
 * Types and formats
 *  - q31_t: int32_t. "Q31 of S" means the integer x stands for x·S/2^31, so the
 *    range is [−S, S) with one LSB = S/2^31. The plain "Q31" is Q31 of 1.
 *  - q15_t: int16_t, likewise with 2^15.
 *  - Power-of-two full scales are given by an exponent e: "Q31, exp e" means
 *    x·2^(e−31), full scale 2^e (so exp 0 is Q31, exp 1 is Q1.30, ...).
 *  - Angles are Q31 of π: x·π/2^31 rad, range [−π, π). This format is a circle:
 *    2^32 steps per turn, so angle sums are computed modulo 2π ON PURPOSE
 *    (wt_q31_angle_add): the wrap of an angle sum is the same physical angle,
 *    not an overflow. Every other quantity saturates; nothing else wraps.
 *  - Q29 (Q2.29, range [−4, 4)) is used for small constant matrices whose
 *    entries must hold ±1 exactly (rotations, axis directions).
 *
 * Arithmetic (inline below): saturating add/sub/neg/abs, rounded multiply
 * (round half up, i.e. + 2^30 then arithmetic shift), saturating shift. The
 * saturating functions clamp to [INT32_MIN, INT32_MAX] and never wrap; they
 * do not report saturation (callers that must know compare or use the _64
 * forms). No function here has undefined behaviour for any input (checked
 * under UBSan by tests/unit/test_fixed_q.c).
 *
 * Conversions (wt_q.c) are done on the IEEE-754 bit pattern with integer
 * operations only, so on the M3 they pull in no soft-float library and give
 * bit-identical results on every target:
 *  - from float: round to nearest, ties away from zero; a finite value out of
 *    range saturates and returns WT_E_RANGE; NaN gives 0 and WT_E_NONFINITE;
 *    ±Inf gives the saturated value and WT_E_NONFINITE. The output is always
 *    written (so a caller that ignores the status still gets a bounded value).
 *  - to float: the exact value rounded to nearest-even float (exact for 24
 *    significant bits or fewer).
 *
 * Functions (wt_q.c), error bounds measured against double over their whole
 * input range (docs/fixed-point.md, tests/unit/test_fixed_q.c):
 *  - wt_q31_sincos: angle Q31 of π -> sin, cos in Q31. Exact octant reduction
 *    on the integer angle, then minimax polynomials (sin: degree 9 odd, cos:
 *    degree 10 even) by Horner in Q31. Max error <= 4 LSB (1.9e-9; measured
 *    3.36 LSB over all 2^32 angles); sin(0),
 *    cos(±π/2), sin(±π) are exactly 0; 1 saturates to INT32_MAX.
 *  - wt_u64_isqrt / wt_q31_sqrt: exact floor / rounded square root, digit by
 *    digit (no multiply, no divide), 32 fixed iterations.
 *  - wt_q31_div: round(num/den · 2^k) correctly rounded, saturating; one
 *    32-bit hardware UDIV seeds a reciprocal, one Newton step and an exact
 *    remainder fix-up finish it: no 64-bit division anywhere.
 *
 * Cost, measured in instructions per call on the Cortex-M3 image (make
 * bench, docs/fixed-point.md; call overhead included): add/sub/mul inline,
 * 1–6 instructions; sincos 115; div 171; isqrt 515; from_f32 67; to_f32 75.
 * All loops have fixed bounds (sincos 5+5 Horner steps, isqrt 32, div
 * 2 Newton steps and <= 8+8 fix-ups); no allocation, no recursion; the
 * only table is the 10 polynomial coefficients.
 */
#ifndef WT_Q_H
#define WT_Q_H

#include <stdint.h>
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t q31_t;
typedef int16_t q15_t;

#define WT_Q31_MAX INT32_MAX
#define WT_Q31_MIN INT32_MIN
#define WT_Q15_MAX INT16_MAX
#define WT_Q15_MIN INT16_MIN
/* Q31 of π: one LSB in rad, and a few angles. */
#define WT_Q31_PI_2 ((q31_t)0x40000000)  /* π/2 */
#define WT_Q31_PI_4 ((q31_t)0x20000000)  /* π/4 */
/* 1.0 in Q29 (Q2.29). */
#define WT_Q29_ONE ((q31_t)0x20000000)
/* Exponents accepted by the conversions (full scale 2^exp). */
#define WT_Q_EXP_MIN (-64)
#define WT_Q_EXP_MAX 64

/* ---------------------------------------------------------------- Q31 */

/* Clamp a 64-bit value to q31. */
static inline q31_t wt_q31_sat64(int64_t x)
{
    return x > (int64_t)INT32_MAX ? INT32_MAX : (x < (int64_t)INT32_MIN ? INT32_MIN : (q31_t)x);
}

/* a + b, saturated. */
static inline q31_t wt_q31_add(q31_t a, q31_t b) { return wt_q31_sat64((int64_t)a + b); }

/* a − b, saturated. */
static inline q31_t wt_q31_sub(q31_t a, q31_t b) { return wt_q31_sat64((int64_t)a - b); }

/* −a, saturated (−INT32_MIN gives INT32_MAX). */
static inline q31_t wt_q31_neg(q31_t a) { return a == INT32_MIN ? INT32_MAX : -a; }

/* |a|, saturated. */
static inline q31_t wt_q31_abs(q31_t a) { return a < 0 ? wt_q31_neg(a) : a; }

/* Rounded arithmetic right shift of a 64-bit value by s in [0, 62]: floor((x + 2^(s−1)) / 2^s).
 * x must satisfy |x| <= 2^62 (true for any product of two int32). */
static inline int64_t wt_q_rshift64(int64_t x, int s)
{
    return s <= 0 ? x : (x + ((int64_t)1 << (s - 1))) >> s;
}

/* a·b in Q31 (Q31 × Q31 -> Q31; more generally Q31-of-A × Q31-of-B is
 * Q31-of-A·B): round(a·b / 2^31), saturated (only −1·−1 saturates). */
static inline q31_t wt_q31_mul(q31_t a, q31_t b)
{
    return wt_q31_sat64(wt_q_rshift64((int64_t)a * b, 31));
}

/* a · 2^n, saturated, for n in [−31, 31]: n >= 0 shifts left with saturation,
 * n < 0 shifts right with rounding (half up). n outside the range is clamped. */
static inline q31_t wt_q31_shl(q31_t a, int n)
{
    if (n > 31) n = 31;
    if (n < -31) n = -31;
    if (n >= 0) return wt_q31_sat64((int64_t)a * ((int64_t)1 << n));
    return (q31_t)wt_q_rshift64(a, -n);
}

/* Angle sum a + b, modulo 2π (Q31 of π): the documented wrap of the angle
 * circle, computed in unsigned arithmetic (no undefined behaviour). */
static inline q31_t wt_q31_angle_add(q31_t a, q31_t b)
{
    const uint32_t s = (uint32_t)a + (uint32_t)b;
    return s >= 0x80000000u ? -(q31_t)(0xFFFFFFFFu - s) - 1 : (q31_t)s;
}

/* Angle difference a − b, modulo 2π, in [−π, π). */
static inline q31_t wt_q31_angle_sub(q31_t a, q31_t b)
{
    const uint32_t s = (uint32_t)a - (uint32_t)b;
    return s >= 0x80000000u ? -(q31_t)(0xFFFFFFFFu - s) - 1 : (q31_t)s;
}

/* ---------------------------------------------------------------- Q15 */

static inline q15_t wt_q15_sat32(int32_t x)
{
    return x > INT16_MAX ? INT16_MAX : (x < INT16_MIN ? INT16_MIN : (q15_t)x);
}
static inline q15_t wt_q15_add(q15_t a, q15_t b) { return wt_q15_sat32((int32_t)a + b); }
static inline q15_t wt_q15_sub(q15_t a, q15_t b) { return wt_q15_sat32((int32_t)a - b); }
static inline q15_t wt_q15_neg(q15_t a) { return a == INT16_MIN ? INT16_MAX : (q15_t)-a; }
static inline q15_t wt_q15_abs(q15_t a) { return a < 0 ? wt_q15_neg(a) : a; }
/* round(a·b / 2^15), saturated (only −1·−1 saturates). */
static inline q15_t wt_q15_mul(q15_t a, q15_t b)
{
    return wt_q15_sat32(((int32_t)a * b + (1 << 14)) >> 15);
}
/* a · 2^n, saturated, n in [−15, 15] (clamped), right shifts rounded. */
static inline q15_t wt_q15_shl(q15_t a, int n)
{
    if (n > 15) n = 15;
    if (n < -15) n = -15;
    if (n >= 0) return wt_q15_sat32((int32_t)a * (1 << n));
    return (q15_t)(((int32_t)a + (1 << (-n - 1))) >> -n);
}
/* Q31 -> Q15, rounded, saturated; Q15 -> Q31 exact. */
static inline q15_t wt_q31_to_q15(q31_t a) { return wt_q15_sat32((int32_t)wt_q_rshift64(a, 16)); }
static inline q31_t wt_q15_to_q31(q15_t a) { return (q31_t)a * 65536; }

/* ---------------------------------------------------------------- conversions */

/* y = round(x · 2^(31−exp)) (Q31, exp; full scale 2^exp), see the header
 * comment for rounding, saturation and NaN. exp outside
 * [WT_Q_EXP_MIN, WT_Q_EXP_MAX] or y == NULL: WT_E_ARG (y = 0 if non-NULL). */
wt_status wt_q31_from_f32(float x, int exp, q31_t *y);

/* x · 2^(exp−31) as the nearest float. exp is clamped to the range above. */
float wt_q31_to_f32(q31_t x, int exp);

/* Q15 twins: y = round(x · 2^(15−exp)). */
wt_status wt_q15_from_f32(float x, int exp, q15_t *y);
float wt_q15_to_f32(q15_t x, int exp);

/* Angle in rad -> Q31 of π. x is first reduced to [−π, π) (modular, exact
 * for |x| <= 4π in the sense of float arithmetic); relative error of the
 * scaling is that of one float multiply (≈ 6e-8, i.e. 2e-7 rad near ±π).
 * NaN/Inf: y = 0, WT_E_NONFINITE. */
wt_status wt_q31_from_rad_f32(float x_rad, q31_t *y);
/* Q31 of π -> rad (nearest float after one multiply). */
float wt_q31_to_rad_f32(q31_t x);

/* Block floating point for config constants: v ≈ m · 2^(−sh) with
 * |m| in [2^30, 2^31) (m = 0, sh = 0 for v = 0). Exact when v has <= 31
 * significant bits (every float does), rounding otherwise. NaN/Inf:
 * WT_E_NONFINITE, m = 0. Used at init time to put gains into 32 bits. */
wt_status wt_q31_normalize_f32(float v, q31_t *m, int *sh);

/* ---------------------------------------------------------------- functions */

/* sin and cos of an angle in Q31 of π, both Q31. s or c may be NULL. */
void wt_q31_sincos(q31_t angle, q31_t *s, q31_t *c);

/* Q15 twin (angle Q15 of π, results Q15): the Q31 routine, rounded. */
void wt_q15_sincos(q15_t angle, q15_t *s, q15_t *c);

/* floor(sqrt(x)) for any 64-bit unsigned x (result < 2^32). */
uint32_t wt_u64_isqrt(uint64_t x);

/* y = round(sqrt(x · 2^31)): the square root in Q31 (x Q31 of S gives y Q31
 * of sqrt(S)), error <= 0.5 LSB. x < 0: y = 0, WT_E_ARG. */
wt_status wt_q31_sqrt(q31_t x, q31_t *y);

/* y = round(num/den · 2^k) (ties away from zero), k in [0, 31].
 * |result| >= 2^31: y saturates (sign of num/den), WT_E_RANGE.
 * den == 0: y = 0 if num == 0 else ±INT32_MAX by the sign of num, WT_E_RANGE.
 * k out of range or y NULL: WT_E_ARG. Otherwise exact (correctly rounded). */
wt_status wt_q31_div(q31_t num, q31_t den, int k, q31_t *y);

#ifdef __cplusplus
}
#endif
#endif
