/* Single-precision instance of wt_torch_impl.inc. */
#include "wt_real_f32.h"
#include "wt_torch_impl.inc"
