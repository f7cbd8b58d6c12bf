/* Single-precision instance of wt_dyn_closed_impl.inc. */
#include "wt_real_f32.h"
#include "wt_dyn_closed_impl.inc"
