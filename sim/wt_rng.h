/*
 * wt_rng.h — the plant models' seeded random numbers (splitmix64, normal
 * deviates by Box–Muller): reproducible noise for the sim/ sensor models
 * written in C (the laser scanner). Header only.
 */
#ifndef WT_SIM_RNG_H
#define WT_SIM_RNG_H

#include <math.h>
#include <stdint.h>

typedef struct { uint64_t s; } wt_sim_rng;

static inline uint64_t wt_sim_rng_u64(wt_sim_rng *g)
{
    uint64_t z = (g->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* uniform in [0, 1) */
static inline double wt_sim_rng_unif(wt_sim_rng *g) { return (double)(wt_sim_rng_u64(g) >> 11) * 0x1.0p-53; }

/* standard normal */
static inline double wt_sim_rng_normal(wt_sim_rng *g)
{
    double u = wt_sim_rng_unif(g);
    if (u < 1e-300) u = 1e-300;
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * wt_sim_rng_unif(g));
}

#endif
