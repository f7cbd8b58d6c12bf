/* Double-precision instance of wt_linalg_impl.inc. */
#include "wt_real_f64.h"
#include "wt_linalg_impl.inc"
