/* Double-precision instance of wt_dyn_closed_impl.inc (host references only). */
#include "wt_real_f64.h"
#include "wt_dyn_closed_impl.inc"
