// Status codes of every core function: 0 is success, negatives are distinct causes.
#ifndef CORE_ERR_H
#define CORE_ERR_H

typedef enum core_err {
    CORE_OK = 0,
    CORE_ERR_ARG = -1,        // a NULL pointer or an argument outside its documented range
    CORE_ERR_NAN = -2,        // a NaN or infinite coordinate or parameter
    CORE_ERR_EMPTY = -3,      // no points where some are needed
    CORE_ERR_CAPACITY = -4,   // input over a compile-time capacity (never truncated)
    CORE_ERR_DEGENERATE = -5, // all points coincident, collinear, or a zero-size shape
    CORE_ERR_STATE = -6,      // call out of order (e.g. query before build)
    CORE_ERR_NO_RIDGE = -7,   // the fit found no ridge in the points
    CORE_ERR_BUDGET = -8,     // evaluation or time budget ran out before anything usable
} core_err;

// A short English description of a status code; never NULL.
const char *core_err_str(core_err e);

#endif
