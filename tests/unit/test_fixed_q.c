/* Q-format arithmetic (firmware/wt_q.h) against double / 128-bit integer
 * references computed here, independently of the firmware code: saturation
 * at INT32_MIN/INT32_MAX, conversions (rounding, NaN, Inf, subnormals),
 * the angle circle, sin/cos over the whole angle range, square roots and
 * the division.
 *
 * The max errors are printed. WT_Q_EXHAUSTIVE=1 sweeps every one of the
 * 2^32 angles (sincos) and 2^31 square-root inputs instead of the strided
 * sweep (minutes, not run by `make test`); docs/fixed-point.md quotes both. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wt_q.h"
#include "wt_test.h"

static int exhaustive(void) { return getenv("WT_Q_EXHAUSTIVE") && atoi(getenv("WT_Q_EXHAUSTIVE")); }

static int64_t clamp64(int64_t v, int64_t lo, int64_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

static float f_from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* Reference: round half away from zero of x·2^(bits−exp), saturated. */
static int64_t ref_from(double x, int exp, int bits, int *sat)
{
    const double v = ldexp(x, bits - exp); /* exact: x has 24 bits */
    const double lim_hi = ldexp(1.0, bits) - 1.0, lim_lo = -ldexp(1.0, bits);
    double r = v < 0 ? -floor(-v + 0.5) : floor(v + 0.5);
    *sat = 0;
    if (r > lim_hi) { r = lim_hi; *sat = 1; }
    if (r < lim_lo) { r = lim_lo; *sat = 1; }
    return (int64_t)r;
}

static void test_saturating_ops(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 31); /* seed stated: 31 */
    const int32_t edge[] = { INT32_MIN, INT32_MIN + 1, -1073741824, -2, -1, 0, 1, 2, 1073741824, INT32_MAX - 1, INT32_MAX };
    const int ne = (int)(sizeof edge / sizeof edge[0]);
    for (int k = 0; k < 200000 + ne * ne; ++k) {
        int32_t a, b;
        if (k < ne * ne) { a = edge[k / ne]; b = edge[k % ne]; }
        else { a = (int32_t)(uint32_t)wt_rng_u64(&g); b = (int32_t)(uint32_t)wt_rng_u64(&g); }
        assert_int_equal(wt_q31_add(a, b), clamp64((int64_t)a + b, INT32_MIN, INT32_MAX));
        assert_int_equal(wt_q31_sub(a, b), clamp64((int64_t)a - b, INT32_MIN, INT32_MAX));
        assert_int_equal(wt_q31_neg(a), clamp64(-(int64_t)a, INT32_MIN, INT32_MAX));
        assert_int_equal(wt_q31_abs(a), clamp64(llabs((long long)a), INT32_MIN, INT32_MAX));
        /* mul: round half up of a·b/2^31 (exact in long double: 62-bit product) */
        const long double pm = (long double)a * (long double)b / 2147483648.0L;
        assert_int_equal(wt_q31_mul(a, b), clamp64((int64_t)floorl(pm + 0.5L), INT32_MIN, INT32_MAX));
        const int n = (int)(wt_rng_u64(&g) % 63) - 31;
        const long double ps = ldexpl((long double)a, n);
        assert_int_equal(wt_q31_shl(a, n), clamp64((int64_t)floorl(ps + 0.5L), INT32_MIN, INT32_MAX));
        /* angle circle: the sum modulo 2^32, as a signed value */
        const uint32_t us = (uint32_t)a + (uint32_t)b, ud = (uint32_t)a - (uint32_t)b;
        int32_t es, ed;
        memcpy(&es, &us, 4);
        memcpy(&ed, &ud, 4);
        assert_int_equal(wt_q31_angle_add(a, b), es);
        assert_int_equal(wt_q31_angle_sub(a, b), ed);
        /* Q15 */
        const int16_t a15 = (int16_t)(a >> 16), b15 = (int16_t)(b >> 16);
        assert_int_equal(wt_q15_add(a15, b15), clamp64((int64_t)a15 + b15, INT16_MIN, INT16_MAX));
        assert_int_equal(wt_q15_sub(a15, b15), clamp64((int64_t)a15 - b15, INT16_MIN, INT16_MAX));
        assert_int_equal(wt_q15_neg(a15), clamp64(-(int64_t)a15, INT16_MIN, INT16_MAX));
        assert_int_equal(wt_q15_abs(a15), clamp64(abs(a15), INT16_MIN, INT16_MAX));
        assert_int_equal(wt_q15_mul(a15, b15), clamp64((int64_t)floor((double)a15 * b15 / 32768.0 + 0.5), INT16_MIN, INT16_MAX));
        const int n15 = (int)(wt_rng_u64(&g) % 31) - 15;
        assert_int_equal(wt_q15_shl(a15, n15), clamp64((int64_t)floor(ldexp(a15, n15) + 0.5), INT16_MIN, INT16_MAX));
        assert_int_equal(wt_q31_to_q15(a), clamp64((int64_t)floor(a / 65536.0 + 0.5), INT16_MIN, INT16_MAX));
        assert_int_equal(wt_q15_to_q31(a15), (int32_t)a15 * 65536);
    }
    /* the documented saturation points */
    assert_int_equal(wt_q31_mul(INT32_MIN, INT32_MIN), INT32_MAX);
    assert_int_equal(wt_q31_add(INT32_MAX, 1), INT32_MAX);
    assert_int_equal(wt_q31_sub(INT32_MIN, 1), INT32_MIN);
    assert_int_equal(wt_q31_neg(INT32_MIN), INT32_MAX);
    assert_int_equal(wt_q31_shl(INT32_MIN, 31), INT32_MIN);
    assert_int_equal(wt_q31_shl(1, 40), INT32_MAX); /* clamped to 31, saturates */
    assert_int_equal(wt_q31_angle_add(INT32_MAX, 1), INT32_MIN); /* π−ε + ε = −π: the circle */
}

static void check_from(float x, int exp)
{
    int sat;
    q31_t y;
    const wt_status st = wt_q31_from_f32(x, exp, &y);
    if (isnan(x)) {
        assert_int_equal(st, WT_E_NONFINITE);
        assert_int_equal(y, 0);
    } else if (isinf(x)) {
        assert_int_equal(st, WT_E_NONFINITE);
        assert_int_equal(y, x > 0 ? INT32_MAX : INT32_MIN);
    } else {
        const int64_t want = ref_from(x, exp, 31, &sat);
        if (y != want) fail_msg("q31_from_f32(%a, %d) = %d, want %lld", (double)x, exp, y, (long long)want);
        assert_int_equal(st, sat ? WT_E_RANGE : WT_OK);
    }
    q15_t y15;
    const wt_status st15 = wt_q15_from_f32(x, exp, &y15);
    if (isnan(x)) {
        assert_int_equal(st15, WT_E_NONFINITE);
        assert_int_equal(y15, 0);
    } else if (isinf(x)) {
        assert_int_equal(st15, WT_E_NONFINITE);
        assert_int_equal(y15, x > 0 ? INT16_MAX : INT16_MIN);
    } else {
        const int64_t want = ref_from(x, exp, 15, &sat);
        if (y15 != want) fail_msg("q15_from_f32(%a, %d) = %d, want %lld", (double)x, exp, y15, (long long)want);
        assert_int_equal(st15, sat ? WT_E_RANGE : WT_OK);
    }
}

static void test_conversions(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 1532); /* seed stated: 1532 */
    /* random bit patterns: every class of float (NaN, Inf, subnormal, normal) */
    for (int k = 0; k < 300000; ++k) {
        const float x = f_from_bits((uint32_t)wt_rng_u64(&g));
        const int exp = (int)(wt_rng_u64(&g) % 129) - 64;
        check_from(x, exp);
        /* values near the representable range, where rounding and saturation matter */
        const float xr = (float)wt_rng_uniform(&g, -1.2, 1.2);
        check_from(xr, 0);
        check_from(xr * 4.0f, 2);
    }
    const float edges[] = { 0.0f, -0.0f, 1.0f, -1.0f, 0x1.fffffep-1f, -0x1.fffffep-1f, 0x1p-32f, -0x1p-32f,
                            0x1.000002p-32f, 0x1p-31f, 0x1.8p-31f, 0x1.8p-30f, -0x1.8p-31f, 1e-45f, FLT_MAX, -FLT_MAX,
                            INFINITY, -INFINITY, NAN, 0x1p-16f, 0x1.0p-17f, 0x1.8p-16f };
    for (unsigned i = 0; i < sizeof edges / sizeof edges[0]; ++i)
        for (int exp = -3; exp <= 3; ++exp) check_from(edges[i], exp);
    /* the documented points */
    q31_t y;
    assert_int_equal(wt_q31_from_f32(-1.0f, 0, &y), WT_OK);
    assert_int_equal(y, INT32_MIN);
    assert_int_equal(wt_q31_from_f32(1.0f, 0, &y), WT_E_RANGE);
    assert_int_equal(y, INT32_MAX);
    assert_int_equal(wt_q31_from_f32(0x1p-32f, 0, &y), WT_OK); /* half an LSB: away from zero */
    assert_int_equal(y, 1);
    assert_int_equal(wt_q31_from_f32(NAN, 0, &y), WT_E_NONFINITE);
    assert_int_equal(y, 0);
    assert_int_equal(wt_q31_from_f32(1.0f, 65, &y), WT_E_ARG);
    assert_int_equal(wt_q31_from_f32(1.0f, 0, NULL), WT_E_ARG);

    /* to float: the exact value rounded to nearest even */
    for (int k = 0; k < 300000; ++k) {
        int32_t x = (int32_t)(uint32_t)wt_rng_u64(&g);
        if (k < 6) x = (int32_t[]){ INT32_MIN, INT32_MAX, 0, 1, -1, 16777217 }[k];
        const int exp = (int)(wt_rng_u64(&g) % 129) - 64;
        const float want = (float)ldexp((double)x, exp - 31);
        const float got = wt_q31_to_f32(x, exp);
        if (memcmp(&want, &got, sizeof want) != 0) fail_msg("q31_to_f32(%d, %d) = %a, want %a", x, exp, (double)got, (double)want);
        const int16_t x15 = (int16_t)x;
        const float w15 = (float)ldexp((double)x15, exp - 15), g15 = wt_q15_to_f32(x15, exp);
        if (memcmp(&w15, &g15, sizeof w15) != 0) fail_msg("q15_to_f32(%d, %d)", x15, exp);
    }

    /* block floating point: exact */
    for (int k = 0; k < 100000; ++k) {
        float v = f_from_bits((uint32_t)wt_rng_u64(&g));
        if (!isfinite(v)) {
            q31_t m;
            int sh;
            assert_int_equal(wt_q31_normalize_f32(v, &m, &sh), WT_E_NONFINITE);
            continue;
        }
        q31_t m;
        int sh;
        assert_int_equal(wt_q31_normalize_f32(v, &m, &sh), WT_OK);
        if (v == 0.0f) { assert_int_equal(m, 0); continue; }
        assert_true(llabs((long long)m) >= (1ll << 30) && llabs((long long)m) < (1ll << 31));
        assert_true(ldexp((double)m, -sh) == (double)v);
    }
}

static void test_angle_conversions(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 2718); /* seed stated: 2718 */
    double worst_to = 0;
    for (int k = 0; k < 300000; ++k) {
        float x = (float)wt_rng_uniform(&g, -20.0, 20.0);
        if (k % 3 == 0) x = (float)wt_rng_uniform(&g, -4.0, 4.0);
        if (k % 7 == 0) x = (float)ldexp(wt_rng_uniform(&g, -1, 1), (int)(wt_rng_u64(&g) % 60) - 40);
        q31_t y;
        assert_int_equal(wt_q31_from_rad_f32(x, &y), WT_OK);
        /* reference: x·2^31/π reduced modulo 2^32 in long double (64-bit
         * mantissa: the product is known to < 1e-6 LSB for |x| < 2^24) */
        long double v = (long double)x * 2147483648.0L / 3.14159265358979323846264338327950288L;
        v = fmodl(v, 4294967296.0L);
        long double r = floorl(v + 0.5L);
        if (r >= 2147483648.0L) r -= 4294967296.0L;
        if (r < -2147483648.0L) r += 4294967296.0L;
        long long want = (long long)r;
        const long long d = ((long long)y - want) & 0xFFFFFFFFll;
        if (!(d == 0 || (fabsl(v - floorl(v) - 0.5L) < 1e-6L && (d == 1 || d == 0xFFFFFFFFll))))
            fail_msg("from_rad(%a) = %d, want %lld", (double)x, y, want);
        /* back to rad: the float nearest to y·π/2^31 (one rounding) */
        const float back = wt_q31_to_rad_f32(y);
        const double exact = (double)y * M_PI / 2147483648.0;
        const float wantf = (float)exact;
        if (back != wantf) {
            /* allowed only when the exact value is (nearly) a tie between two floats */
            const double ulp = ldexp(1.0, ilogb(exact) - 23);
            if (fabs(fabs(exact - (double)wantf) - ulp / 2) > 1e-6 * ulp) fail_msg("to_rad(%d) = %a, want %a", y, (double)back, (double)wantf);
        }
        const double e = fabs((double)back - exact);
        if (e > worst_to) worst_to = e;
    }
    q31_t y;
    assert_int_equal(wt_q31_from_rad_f32((float)M_PI_2, &y), WT_OK);
    /* float(π/2) = π/2 + 4.37e-8 rad, i.e. 29.9 LSB above 2^30 */
    assert_int_equal(y, 0x40000000 + 30);
    assert_int_equal(wt_q31_from_rad_f32(NAN, &y), WT_E_NONFINITE);
    assert_int_equal(y, 0);
    assert_int_equal(wt_q31_from_rad_f32(INFINITY, &y), WT_E_NONFINITE);
    assert_int_equal(wt_q31_from_rad_f32(3e7f, &y), WT_E_RANGE);
    assert_int_equal(wt_q31_from_rad_f32(1e-40f, &y), WT_OK);
    assert_int_equal(y, 0);
    assert_true(wt_q31_to_rad_f32(INT32_MIN) == -(float)M_PI);
    print_message("angle conversion: to_rad worst %.3g rad\n", worst_to);
}

/* sin/cos of every k-th angle plus windows around the octant boundaries;
 * returns the worst error in LSB. */
static void test_sincos(void **state)
{
    (void)state;
    const uint64_t stride = exhaustive() ? 1 : 4093; /* prime: hits every residue class mod 2^k evenly */
    double worst_s = 0, worst_c = 0;
    uint32_t at_s = 0, at_c = 0;
    for (uint64_t u = 0; u < (1ull << 32); u += stride) {
        const q31_t a = (q31_t)(uint32_t)u;
        q31_t s, c;
        wt_q31_sincos(a, &s, &c);
        const double th = (double)a * (M_PI / 2147483648.0);
        const double es = fabs((double)s - sin(th) * 2147483648.0), ec = fabs((double)c - cos(th) * 2147483648.0);
        if (es > worst_s) { worst_s = es; at_s = (uint32_t)u; }
        if (ec > worst_c) { worst_c = ec; at_c = (uint32_t)u; }
    }
    for (int oct = 0; oct < 8; ++oct)
        for (int d = -3000; d <= 3000; ++d) {
            const q31_t a = (q31_t)((uint32_t)oct * 0x20000000u + (uint32_t)d);
            q31_t s, c;
            wt_q31_sincos(a, &s, &c);
            const double th = (double)a * (M_PI / 2147483648.0);
            const double es = fabs((double)s - sin(th) * 2147483648.0), ec = fabs((double)c - cos(th) * 2147483648.0);
            if (es > worst_s) { worst_s = es; at_s = (uint32_t)a; }
            if (ec > worst_c) { worst_c = ec; at_c = (uint32_t)a; }
        }
    print_message("sincos q31 (%s): worst sin %.3f LSB at 0x%08x, cos %.3f LSB at 0x%08x\n",
                  stride == 1 ? "all 2^32 angles" : "every 4093rd angle + octant edges", worst_s, at_s, worst_c, at_c);
    /* bound: documented 4 LSB (= 1.9e-9); the fit error is 0.004 LSB, the rest
     * is the rounding of five Horner steps (<= 0.5 LSB each) and the final product */
    assert_true(worst_s <= 4.0 && worst_c <= 4.0);
    /* exact values */
    q31_t s, c;
    wt_q31_sincos(0, &s, &c);
    assert_int_equal(s, 0);
    assert_int_equal(c, INT32_MAX);
    wt_q31_sincos(WT_Q31_PI_2, &s, &c);
    assert_int_equal(s, INT32_MAX);
    assert_int_equal(c, 0);
    wt_q31_sincos(INT32_MIN, &s, &c); /* −π */
    assert_int_equal(s, 0);
    assert_int_equal(c, -INT32_MAX);
    wt_q31_sincos(-WT_Q31_PI_2, &s, NULL);
    assert_int_equal(s, -INT32_MAX);
    /* Q15: within 1 LSB of the Q15 value of the true sin/cos */
    double w15 = 0;
    for (int a = INT16_MIN; a <= INT16_MAX; ++a) {
        q15_t s15, c15;
        wt_q15_sincos((q15_t)a, &s15, &c15);
        const double th = a * (M_PI / 32768.0);
        /* the true value 1.0 is not representable: compare with the saturated one */
        const double e = fmax(fabs(s15 - fmin(sin(th) * 32768.0, 32767.0)), fabs(c15 - fmin(cos(th) * 32768.0, 32767.0)));
        if (e > w15) w15 = e;
    }
    print_message("sincos q15 (all 2^16 angles): worst %.3f LSB\n", w15);
    assert_true(w15 <= 0.51); /* Q31 result rounded once: 0.5 LSB + 4 Q31 LSB */
}

static void test_sqrt(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 1414); /* seed stated: 1414 */
    /* isqrt: exact floor, checked with 128-bit products */
    for (int k = 0; k < 300000; ++k) {
        uint64_t x = wt_rng_u64(&g) >> (wt_rng_u64(&g) % 64);
        if (k < 4) x = (uint64_t[]){ 0, 1, UINT64_MAX, (uint64_t)UINT32_MAX * UINT32_MAX }[k];
        if (k % 5 == 1) { const uint64_t r = x >> 32; x = r * r - (k % 2); }
        const unsigned __int128 r = wt_u64_isqrt(x);
        assert_true(r * r <= x && (r + 1) * (r + 1) > x);
    }
    /* q31 sqrt: within 0.5 LSB */
    double worst = 0;
    const uint64_t stride = exhaustive() ? 1 : 2039;
    for (uint64_t x = 0; x <= INT32_MAX; x += stride) {
        q31_t y;
        assert_int_equal(wt_q31_sqrt((q31_t)x, &y), WT_OK);
        const double e = fabs((double)y - sqrt((double)x * 2147483648.0));
        if (e > worst) worst = e;
    }
    q31_t y;
    assert_int_equal(wt_q31_sqrt(INT32_MAX, &y), WT_OK);
    assert_int_equal(y, INT32_MAX);
    assert_int_equal(wt_q31_sqrt(0, &y), WT_OK);
    assert_int_equal(y, 0);
    assert_int_equal(wt_q31_sqrt(-1, &y), WT_E_ARG);
    assert_int_equal(y, 0);
    assert_int_equal(wt_q31_sqrt(INT32_MIN, &y), WT_E_ARG);
    print_message("sqrt q31 (%s): worst %.4f LSB\n", stride == 1 ? "all 2^31 inputs" : "every 2039th input", worst);
    assert_true(worst <= 0.5 + 1e-9);
}

/* reference: round(num·2^k/den), ties away from zero, with 128-bit integers */
static long long ref_div(int32_t num, int32_t den, int k, int *sat)
{
    const int neg = (num < 0) != (den < 0);
    const unsigned __int128 N = (unsigned __int128)llabs((long long)num) << k;
    const unsigned __int128 D = (unsigned __int128)llabs((long long)den);
    unsigned __int128 q = N / D;
    if (2 * (N - q * D) >= D) ++q;
    const unsigned __int128 lim = neg ? ((unsigned __int128)1 << 31) : (unsigned __int128)INT32_MAX;
    *sat = q > lim;
    if (q > lim) q = lim;
    return neg ? -(long long)q : (long long)q;
}

static void test_div(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 8128); /* seed stated: 8128 */
    const int32_t edge[] = { INT32_MIN, INT32_MIN + 1, -65536, -3, -1, 1, 2, 3, 65535, 1 << 30, INT32_MAX - 1, INT32_MAX };
    const int ne = (int)(sizeof edge / sizeof edge[0]);
    long n_ok = 0, n_sat = 0;
    for (int k = 0; k < 600000 + ne * ne * 32; ++k) {
        int32_t a, b;
        int sh;
        if (k < ne * ne * 32) { a = edge[(k / 32) / ne]; b = edge[(k / 32) % ne]; sh = k % 32; }
        else {
            a = (int32_t)(uint32_t)wt_rng_u64(&g) >> (wt_rng_u64(&g) % 31);
            b = (int32_t)(uint32_t)wt_rng_u64(&g) >> (wt_rng_u64(&g) % 31);
            sh = (int)(wt_rng_u64(&g) % 32);
            if (b == 0) b = 1;
        }
        int sat;
        const long long want = ref_div(a, b, sh, &sat);
        q31_t y;
        const wt_status st = wt_q31_div(a, b, sh, &y);
        if (y != want) fail_msg("div(%d, %d, %d) = %d, want %lld", a, b, sh, y, want);
        assert_int_equal(st, sat ? WT_E_RANGE : WT_OK);
        if (sat) ++n_sat; else ++n_ok;
    }
    q31_t y;
    assert_int_equal(wt_q31_div(5, 0, 3, &y), WT_E_RANGE);
    assert_int_equal(y, INT32_MAX);
    assert_int_equal(wt_q31_div(-5, 0, 3, &y), WT_E_RANGE);
    assert_int_equal(y, -INT32_MAX);
    assert_int_equal(wt_q31_div(0, 0, 3, &y), WT_E_RANGE);
    assert_int_equal(y, 0);
    assert_int_equal(wt_q31_div(1, 1, 32, &y), WT_E_ARG);
    assert_int_equal(wt_q31_div(1, 1, -1, &y), WT_E_ARG);
    print_message("div q31: %ld exact results, %ld saturated (all correctly rounded)\n", n_ok, n_sat);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_saturating_ops),   cmocka_unit_test(test_conversions),
        cmocka_unit_test(test_angle_conversions), cmocka_unit_test(test_sincos),
        cmocka_unit_test(test_sqrt),             cmocka_unit_test(test_div),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
