/* Double-precision instance of wt_spline_impl.inc. */
#include "wt_real_f64.h"
#include "wt_spline_impl.inc"
