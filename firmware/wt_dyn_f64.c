/* Double-precision instance of wt_dyn_impl.inc (host references only; not linked
 * into target images). */
#include "wt_real_f64.h"
#include "wt_dyn_impl.inc"
