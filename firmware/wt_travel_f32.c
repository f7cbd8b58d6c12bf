/* Single-precision instance of wt_travel_impl.inc. */
#include "wt_real_f32.h"
#include "wt_travel_impl.inc"
