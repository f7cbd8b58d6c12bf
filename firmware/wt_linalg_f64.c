/* Double-precision instance of wt_linalg_impl.inc. */
#include "wt_real_f64.h"
#include "wt_linalg_impl.inc"

#include <math.h>

void wt_sincos_f64(double x, double *s, double *c)
{
    *s = sin(x);
    *c = cos(x);
}
