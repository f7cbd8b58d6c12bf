/* Single-precision instance of wt_seam_impl.inc. */
#include "wt_real_f32.h"
#include "wt_seam_impl.inc"
