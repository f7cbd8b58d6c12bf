/* Single-precision instance of wt_kin_impl.inc. */
#include "wt_real_f32.h"
#include "wt_kin_impl.inc"
