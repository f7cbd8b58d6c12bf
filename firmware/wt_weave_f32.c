/* Single-precision instance of wt_weave_impl.inc. */
#include "wt_real_f32.h"
#include "wt_weave_impl.inc"
