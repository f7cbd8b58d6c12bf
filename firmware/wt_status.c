#include "wt_status.h"

const char *wt_status_str(wt_status st)
{
    switch (st) {
    case WT_OK: return "ok";
    case WT_E_ARG: return "invalid-argument";
    case WT_E_NONFINITE: return "non-finite-input";
    case WT_E_SINGULAR: return "singular";
    case WT_E_MAXITER: return "max-iterations";
    case WT_E_UNREACHABLE: return "unreachable";
    case WT_E_LIMIT: return "joint-limit";
    case WT_E_NOT_CONVERGED: return "not-converged";
    case WT_E_NO_INTERSECTION: return "no-intersection";
    case WT_E_RANGE: return "out-of-range";
    case WT_E_STATE: return "bad-state";
    case WT_E_CAPACITY: return "capacity";
    case WT_STATUS_COUNT: break;
    }
    return "unknown";
}
