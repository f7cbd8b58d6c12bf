/* Double-precision instance of wt_torch_impl.inc. */
#include "wt_real_f64.h"
#include "wt_torch_impl.inc"
