/*
 * wt_template.h — helpers for the numeric templates (*_impl.inc): the small
 * dense kernels are written once as always-inline cores taking their size,
 * and instantiated for the sizes the control cycle uses (2, 3, 6), where the
 * compiler unrolls their loops completely (about 3× fewer instructions on
 * the Cortex-M4F than a loop with a run-time bound); any other size runs the
 * same core with the bound at run time.
 *
 *   WT_LA_CORE                 the storage class of such a core
 *   WT_LA_BY_SIZE(n, c2, c3, c6, cx)   run c2/c3/c6 for n = 2/3/6, else cx
 */
#ifndef WT_TEMPLATE_H
#define WT_TEMPLATE_H

#if defined(__GNUC__)
#define WT_LA_CORE static inline __attribute__((always_inline))
#else
#define WT_LA_CORE static inline
#endif

/* Unroll the next loop completely where its bound is a constant (GCC; the
 * other compilers decide alone). */
#if defined(__GNUC__) && !defined(__clang__)
#define WT_UNROLL _Pragma("GCC unroll 6")
#else
#define WT_UNROLL
#endif

#define WT_LA_BY_SIZE(n, call2, call3, call6, callx) \
    do {                                            \
        switch (n) {                                \
        case 2: call2; break;                       \
        case 3: call3; break;                       \
        case 6: call6; break;                       \
        default: callx; break;                      \
        }                                           \
    } while (0)

#endif
