/* wt_q.c — fixed-point conversions and functions (see wt_q.h).
 * Integer arithmetic only: no float operation, no libm, no 64-bit division,
 * so the Cortex-M3 build references no soft-float or division helper
 * (checked by hal/cortexm/backend.mk). */
#include "wt_q.h"

typedef union {
    float f;
    uint32_t u;
} fbits;

/* count of leading zeros, x != 0 (CLZ on ARMv7-M) */
static inline int clz32(uint32_t x) { return __builtin_clz((unsigned int)x); }

static inline int clz64(uint64_t x)
{
    const uint32_t hi = (uint32_t)(x >> 32);
    return hi ? clz32(hi) : 32 + clz32((uint32_t)x);
}

/* ---------------------------------------------------------------- conversions */

/* y = round(x · 2^(bits−exp)), saturated to [−2^bits, 2^bits − 1]. */
static wt_status from_f32(float x, int exp, int bits, int32_t *y)
{
    const int32_t maxv = (int32_t)(((uint64_t)1 << bits) - 1u), minv = -maxv - 1;
    if (exp < WT_Q_EXP_MIN || exp > WT_Q_EXP_MAX) {
        *y = 0;
        return WT_E_ARG;
    }
    fbits b;
    b.f = x;
    const int neg = (int)(b.u >> 31);
    const int E = (int)((b.u >> 23) & 0xFFu);
    const uint32_t frac = b.u & 0x7FFFFFu;
    if (E == 0xFF) {
        *y = frac ? 0 : (neg ? minv : maxv);
        return WT_E_NONFINITE;
    }
    if (E == 0 && frac == 0u) {
        *y = 0;
        return WT_OK;
    }
    const uint32_t m = E ? (frac | 0x800000u) : frac; /* x = ±m · 2^e2 */
    const int e2 = E ? E - 150 : -149;
    const int sh = e2 + bits - exp; /* |y| = m · 2^sh */
    const uint64_t lim = neg ? ((uint64_t)1 << bits) : (uint64_t)maxv;
    uint64_t mag;
    if (sh >= 0) {
        if (sh > 39) { /* m >= 1: certainly beyond 2^39 > 2^bits */
            *y = neg ? minv : maxv;
            return WT_E_RANGE;
        }
        mag = (uint64_t)m << sh;
    } else {
        const int s = -sh;
        mag = s > 25 ? 0u : (((uint64_t)m + ((uint64_t)1 << (s - 1))) >> s); /* half away from 0 */
    }
    if (mag > lim) {
        *y = neg ? minv : maxv;
        return WT_E_RANGE;
    }
    *y = neg ? (int32_t)(-(int64_t)mag) : (int32_t)mag;
    return WT_OK;
}

/* The float nearest to p · 2^e (p != 0), round half to even, sign given.
 * The callers keep the result a normal float. */
static float u64_to_f32(uint64_t p, int e, int neg)
{
    int n = 63 - clz64(p); /* MSB index */
    uint32_t mant;
    if (n > 23) {
        const int s = n - 23;
        const uint64_t rem = p & (((uint64_t)1 << s) - 1u), half = (uint64_t)1 << (s - 1);
        mant = (uint32_t)(p >> s);
        if (rem > half || (rem == half && (mant & 1u))) ++mant;
        if (mant == 0x1000000u) { /* rounded up to the next power of two */
            mant = 0x800000u;
            ++n;
        }
    } else {
        mant = (uint32_t)(p << (23 - n));
    }
    const int E = n + e + 127;
    fbits b;
    b.u = ((uint32_t)neg << 31) | ((uint32_t)E << 23) | (mant & 0x7FFFFFu);
    return b.f;
}

static float to_f32(int32_t x, int exp, int bits)
{
    if (x == 0) return 0.0f;
    if (exp < WT_Q_EXP_MIN) exp = WT_Q_EXP_MIN;
    if (exp > WT_Q_EXP_MAX) exp = WT_Q_EXP_MAX;
    const int neg = x < 0;
    const uint64_t mag = neg ? (uint64_t)(-(int64_t)x) : (uint64_t)x;
    return u64_to_f32(mag, exp - bits, neg);
}

wt_status wt_q31_from_f32(float x, int exp, q31_t *y)
{
    if (!y) return WT_E_ARG;
    int32_t v;
    const wt_status st = from_f32(x, exp, 31, &v);
    *y = v;
    return st;
}

float wt_q31_to_f32(q31_t x, int exp) { return to_f32(x, exp, 31); }

wt_status wt_q15_from_f32(float x, int exp, q15_t *y)
{
    if (!y) return WT_E_ARG;
    int32_t v;
    const wt_status st = from_f32(x, exp, 15, &v);
    *y = (q15_t)v;
    return st;
}

float wt_q15_to_f32(q15_t x, int exp) { return to_f32(x, exp, 15); }

/* 2^62/π, rounded: x_rad · 2^31/π = m·2^e2 · K · 2^−31. */
#define INV_PI_2P62 1467945251641000613ull
/* π·2^61, rounded: Q31 of π -> rad is |x| · K · 2^−92. */
#define PI_2P61 7244019458077122842ull

wt_status wt_q31_from_rad_f32(float x_rad, q31_t *y)
{
    if (!y) return WT_E_ARG;
    fbits b;
    b.f = x_rad;
    const int neg = (int)(b.u >> 31);
    const int E = (int)((b.u >> 23) & 0xFFu);
    const uint32_t frac = b.u & 0x7FFFFFu;
    *y = 0;
    if (E == 0xFF) return WT_E_NONFINITE;
    if (E >= 150) return WT_E_RANGE; /* |x| >= 2^24 rad: the float's ULP is >= 2 rad */
    if (E == 0) return WT_OK;        /* subnormal: rounds to 0 */
    const uint64_t m = frac | 0x800000u;
    const int t = 31 - (E - 150); /* |y| = m·K / 2^t, t in [31, 180] */
    /* 96-bit product m·K in three 32-bit limbs */
    const uint64_t lo = m * (INV_PI_2P62 & 0xFFFFFFFFu);
    const uint64_t mid = m * (INV_PI_2P62 >> 32) + (lo >> 32);
    const uint32_t l0 = (uint32_t)lo, l1 = (uint32_t)mid, l2 = (uint32_t)(mid >> 32);
    /* v = floor(P / 2^(t−1)) mod 2^33, then round half up: (v + 1) >> 1 */
    const int s = t - 1;
    uint64_t v;
    if (s >= 96) v = 0;
    else if (s >= 64) v = (uint64_t)l2 >> (s - 64);
    else if (s >= 32) v = ((uint64_t)l2 << 32 | l1) >> (s - 32);
    else v = (((uint64_t)l1 << 32 | l0) >> s) | ((uint64_t)l2 << (64 - s));
    const uint32_t mag = (uint32_t)((v + 1u) >> 1); /* modulo 2^32: the angle circle */
    const uint32_t u = neg ? 0u - mag : mag;
    *y = u >= 0x80000000u ? -(q31_t)(0xFFFFFFFFu - u) - 1 : (q31_t)u;
    return WT_OK;
}

float wt_q31_to_rad_f32(q31_t x)
{
    if (x == 0) return 0.0f;
    const int neg = x < 0;
    const uint64_t mag = neg ? (uint64_t)(-(int64_t)x) : (uint64_t)x; /* <= 2^31 */
    /* mag · PI_2P61 / 2^92 = mag·π/2^31; keep the top 64 bits of the 96-bit product */
    const uint64_t lo = mag * (PI_2P61 & 0xFFFFFFFFu);
    const uint64_t hi = mag * (PI_2P61 >> 32) + (lo >> 32); /* product = hi·2^32 + (lo & mask) */
    /* hi has at most 63 bits; the dropped low word only matters for the
     * rounding tie, which a product with the irrational constant never hits */
    return u64_to_f32(hi | ((uint32_t)lo ? 1u : 0u), 32 - 92, neg);
}

wt_status wt_q31_normalize_f32(float v, q31_t *m, int *sh)
{
    if (!m || !sh) return WT_E_ARG;
    *m = 0;
    *sh = 0;
    fbits b;
    b.f = v;
    const int neg = (int)(b.u >> 31);
    const int E = (int)((b.u >> 23) & 0xFFu);
    const uint32_t frac = b.u & 0x7FFFFFu;
    if (E == 0xFF) return WT_E_NONFINITE;
    if (E == 0 && frac == 0u) return WT_OK;
    uint32_t mant = E ? (frac | 0x800000u) : frac; /* v = ±mant · 2^e2 */
    int e2 = E ? E - 150 : -149;
    const int z = clz32(mant) - 1; /* shift mant to [2^30, 2^31) */
    mant <<= z;
    e2 -= z;
    *m = neg ? -(q31_t)mant : (q31_t)mant;
    *sh = -e2;
    return WT_OK;
}

/* ---------------------------------------------------------------- sin, cos */

/* round(a·b / 2^31) when the caller knows the result fits in 32 bits */
static inline q31_t mulr(q31_t a, q31_t b) { return (q31_t)(((int64_t)a * b + 0x40000000) >> 31); }

/* generated by scripts/gen-qtrig.py: fit error sin 1.70e-12, cos 6.17e-14 */
static const q31_t sin_c[5] = { 1686629713, -173399666, 5348077, -78537, 663 };
static const q31_t cos_c[5] = { 662337939, -34046945, 700062, -7711, 52 };

void wt_q31_sincos(q31_t angle, q31_t *s, q31_t *c)
{
    /* Fold exactly: v = angle + π/4 (mod 2π), quadrant k = top two bits,
     * t = the rest − π/4 in [−π/4, π/4): angle = t + k·π/2. */
    const uint32_t v = (uint32_t)angle + 0x20000000u;
    const unsigned k = (unsigned)(v >> 30);
    const int32_t t = (int32_t)(v & 0x3FFFFFFFu) - 0x20000000;
    const q31_t z = t * 4; /* t/(π/4) in Q31, [−1, 1) */
    /* w = z² in Q31 = t²/2^27, rounded; t = −2^29 gives 2^31: saturate */
    const uint32_t wu = (uint32_t)(((uint64_t)((int64_t)t * t) + (1u << 26)) >> 27);
    const q31_t w = (q31_t)(wu - (wu >> 31)); /* [0, INT32_MAX] */
    /* Horner in Q31: every partial sum stays below 0.79 (sin) / 0.31 (cos),
     * so 32-bit accumulators and one SMULL per step suffice */
    q31_t p = sin_c[4];
    for (int i = 3; i >= 0; --i) p = sin_c[i] + mulr(w, p);
    const q31_t st = mulr(z, p); /* |st| <= 0.7072 */
    q31_t h = cos_c[4];
    for (int i = 3; i >= 0; --i) h = cos_c[i] + mulr(w, h);
    const q31_t hw = mulr(w, h);           /* 1 − cos, in [0, 0.2929] */
    const q31_t ct = hw == 0 ? INT32_MAX : (q31_t)(0x80000000u - (uint32_t)hw);
    q31_t so, co;
    switch (k) {
    case 0: so = st; co = ct; break;
    case 1: so = ct; co = -st; break;
    case 2: so = -st; co = -ct; break;
    default: so = -ct; co = st; break;
    }
    if (s) *s = so;
    if (c) *c = co;
}

void wt_q15_sincos(q15_t angle, q15_t *s, q15_t *c)
{
    q31_t s31, c31;
    wt_q31_sincos(wt_q15_to_q31(angle), &s31, &c31);
    if (s) *s = wt_q31_to_q15(s31);
    if (c) *c = wt_q31_to_q15(c31);
}

/* ---------------------------------------------------------------- sqrt */

uint32_t wt_u64_isqrt(uint64_t x)
{
    uint64_t res = 0, one = (uint64_t)1 << 62;
    for (int i = 0; i < 32; ++i) { /* fixed count: constant time */
        if (x >= res + one) {
            x -= res + one;
            res = (res >> 1) + one;
        } else {
            res >>= 1;
        }
        one >>= 2;
    }
    return (uint32_t)res;
}

wt_status wt_q31_sqrt(q31_t x, q31_t *y)
{
    if (!y) return WT_E_ARG;
    if (x < 0) {
        *y = 0;
        return WT_E_ARG;
    }
    const uint64_t X = (uint64_t)x << 31;
    uint64_t r = wt_u64_isqrt(X);
    if (X - r * r > r) ++r; /* round to nearest */
    *y = r > (uint64_t)INT32_MAX ? INT32_MAX : (q31_t)r;
    return WT_OK;
}

/* ---------------------------------------------------------------- division */

/* ≈ 2^63 / b for b in [2^31, 2^32), relative error < 2^−30: a 32-bit UDIV
 * gives 16 correct bits, two Newton steps x += x·(1 − b·x/2^63) the rest.
 * Every product is a single 32×32->64 multiply (UMULL/SMULL). */
static uint32_t recip63(uint32_t b)
{
    int64_t x = (int64_t)((0xFFFFFFFFu / (b >> 16)) << 15); /* ≈ 2^48/b · 2^15, < 2^32 */
    for (int i = 0; i < 2; ++i) {
        const uint64_t p = (uint64_t)b * (uint32_t)x;                 /* ≈ 2^63 */
        const int64_t e = (int64_t)(p >> 1) - ((int64_t)1 << 62);      /* (b·x − 2^63)/2 */
        const int32_t es = (int32_t)(e >> 30);                         /* |es| < 2^18 */
        x -= ((int64_t)(int32_t)((uint32_t)x >> 1) * es) >> 31;        /* x·e/2^62 */
        if (x > (int64_t)0xFFFFFFFFu) x = (int64_t)0xFFFFFFFFu;
        if (x < (int64_t)0x80000000u) x = (int64_t)0x80000000u;
    }
    return (uint32_t)x;
}

wt_status wt_q31_div(q31_t num, q31_t den, int k, q31_t *y)
{
    if (!y) return WT_E_ARG;
    if (k < 0 || k > 31) {
        *y = 0;
        return WT_E_ARG;
    }
    if (den == 0) {
        *y = num == 0 ? 0 : (num > 0 ? INT32_MAX : -INT32_MAX);
        return WT_E_RANGE;
    }
    if (num == 0) {
        *y = 0;
        return WT_OK;
    }
    const int neg = (num < 0) != (den < 0);
    const uint32_t an = num < 0 ? (uint32_t)(-(int64_t)num) : (uint32_t)num; /* <= 2^31 */
    const uint32_t bn = den < 0 ? (uint32_t)(-(int64_t)den) : (uint32_t)den;
    const uint64_t N = (uint64_t)an << k; /* <= 2^62 */
    const uint64_t lim = neg ? (uint64_t)1 << 31 : (uint64_t)INT32_MAX;
    /* round(N/bn) > lim  <=>  2N >= (2·lim + 1)·bn */
    if (2u * N >= (2u * lim + 1u) * bn) {
        *y = neg ? INT32_MIN : INT32_MAX;
        return WT_E_RANGE;
    }
    const int sb = clz32(bn), ta = clz32(an);
    const uint32_t b = bn << sb, a = an << ta; /* both in [2^31, 2^32) */
    const uint64_t m = ((uint64_t)a * recip63(b)) >> 32; /* ≈ a·2^31/b, error < 3 */
    const int sh = 31 + ta - sb - k; /* N/bn = m · 2^−sh */
    uint64_t Q;
    if (sh >= 64) Q = 0;
    else if (sh >= 0) Q = m >> sh;
    else Q = m << (-sh > 2 ? 2 : -sh); /* only at the saturation edge; fixed below */
    if (Q > lim + 1u) Q = lim + 1u;
    /* exact fix-up to floor(N/bn) with the remainder; the estimate is within
     * a few units, the bounds are generous (tests check exactness) */
    int64_t r = (int64_t)N - (int64_t)((uint64_t)(uint32_t)Q * bn); /* Q <= 2^31 + 1 */
    for (int i = 0; i < 8 && r < 0; ++i) {
        --Q;
        r += bn;
    }
    for (int i = 0; i < 8 && r >= (int64_t)bn; ++i) {
        ++Q;
        r -= bn;
    }
    if (2 * r >= (int64_t)bn) ++Q; /* ties away from zero */
    if (Q > lim) Q = lim;          /* cannot happen after the check above */
    *y = neg ? (q31_t)(-(int64_t)Q) : (q31_t)Q;
    return WT_OK;
}
