/* Single-precision instance of wt_dyn_impl.inc (the firmware path). */
#include "wt_real_f32.h"
#include "wt_dyn_impl.inc"
