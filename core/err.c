// Text for status codes, so every front end reports the same cause in the same words.
#include "err.h" // core_err

const char *core_err_str(core_err e) {
    switch (e) {
    case CORE_OK: return "ok";
    case CORE_ERR_ARG: return "invalid argument";
    case CORE_ERR_NAN: return "NaN or infinite value";
    case CORE_ERR_EMPTY: return "no points";
    case CORE_ERR_CAPACITY: return "over capacity";
    case CORE_ERR_DEGENERATE: return "degenerate input";
    case CORE_ERR_STATE: return "call out of order";
    case CORE_ERR_NO_RIDGE: return "no ridge found";
    case CORE_ERR_BUDGET: return "budget exhausted";
    }
    return "unknown error";
}
