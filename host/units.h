/*
 * units.h — numbers and physical quantities as people type them: on the
 * command line, in robot files, in seam and weave specs. The one parser
 * every option and key goes through, so a unit accepted in one place is
 * accepted wherever that quantity is asked for. Host only.
 *
 * Numbers (wt_parse_number): a decimal literal ("1", "-2.5", "1e-3", ".5";
 * no hex, inf or nan), or [sign][k*]pi[/m] with k, m decimal literals ("pi/2",
 * "-pi", "2*pi", "3*pi/4"). "inf", "nan" (any case) and values beyond the
 * double range are WT_NUM_RANGE;
 * values below it (subnormal, or 0 after rounding) are numbers like any
 * other. Whitespace is not skipped.
 *
 * Quantities (wt_parse_quantity): a number with an optional unit suffix of
 * the quantity's kind, no space between ("10mm/s", "60cm/min", "2mm",
 * "45deg", "2min"), converted to SI. A bare number is in the context's unit
 * (bare_factor: 1 when it is SI, pi/180 where the context is degrees). The
 * pi forms take no suffix: they are radians (in an angle) or plain numbers.
 *
 *   LENGTH         m, cm, mm, um, in                       -> m
 *   SPEED          m/s, cm/s, mm/s, m/min, cm/min, mm/min, in/min  -> m/s
 *   ANGLE          rad, mrad, deg                          -> rad
 *   ANGULAR_SPEED  rad/s, deg/s                            -> rad/s
 *   ACCEL          m/s^2, cm/s^2, mm/s^2 (or m/s², …)      -> m/s²
 *   JERK           m/s^3, cm/s^3, mm/s^3 (or m/s³, …)      -> m/s³
 *   TIME           s, ms, min                              -> s
 *   FREQUENCY      Hz, kHz                                 -> Hz
 *   NONE           no suffix
 * (the unit names are case-sensitive: "mm", not "MM"; "Hz".)
 */
#ifndef WT_HOST_UNITS_H
#define WT_HOST_UNITS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    WT_Q_NONE = 0,
    WT_Q_LENGTH,
    WT_Q_SPEED,
    WT_Q_ANGLE,
    WT_Q_ANGULAR_SPEED,
    WT_Q_TIME,
    WT_Q_FREQUENCY,
    WT_Q_ACCEL,
    WT_Q_JERK,
    WT_Q_KIND_COUNT
} wt_qty;

/* Results of the parsers. */
#define WT_NUM_OK 0
#define WT_NUM_JUNK (-1)     /* not a number */
#define WT_NUM_RANGE (-2)    /* overflow, or a non-finite result (1e308*pi) */
#define WT_NUM_UNIT (-3)     /* a number with a suffix that is no unit of this kind */

/* A number (see above). 0, WT_NUM_JUNK or WT_NUM_RANGE. s NULL: junk. */
int wt_parse_number(const char *s, double *out);

/* A quantity of kind q in SI: 0, WT_NUM_JUNK, WT_NUM_RANGE (also when the
 * conversion overflows) or WT_NUM_UNIT. */
int wt_parse_quantity(const char *s, wt_qty q, double bare_factor, double *si);

/* "m, cm, mm, um, in" for messages; "" for NONE. */
const char *wt_qty_units(wt_qty q);

/* "length", "speed", … for messages. */
const char *wt_qty_name(wt_qty q);

/* One line for a failed parse of `what` = s: "'s' is not a number",
 * "'s' is out of range", "'s': 'X' is not a unit of length (m, cm, mm, um, in)". */
void wt_qty_why(int rc, const char *s, wt_qty q, char *why, size_t whylen);

#ifdef __cplusplus
}
#endif
#endif
