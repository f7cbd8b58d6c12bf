/* Double-precision instance of wt_kin_impl.inc. */
#include "wt_real_f64.h"
#include "wt_kin_impl.inc"
