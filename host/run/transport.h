/*
 * transport.h — how the supervisor of `weldtrack run` (sup.c) reaches a
 * controller and its plant: a `const` ops table plus the transport's own
 * context (Zephyr's driver model: one file per transport, optional ops
 * wrapped). The supervisor knows nothing of processes, sockets or buses; a
 * transport knows nothing of the run's life cycle.
 *
 *   inproc   tr_inproc.c  controller and simulator in this process, lockstep
 *   lcm      tr_lcm.c     `weldtrack ctrl --hal lcm` + `weldtrack sim --io lcm`
 *   can      tr_can.c     `weldtrack ctrl --hal can` + `weldtrack sim --io can`
 *
 * A fourth transport is one file defining one `wt_transport` and one row in
 * transports.c; `--transport NAME` finds it there.
 *
 * Calls, all from the supervisor's one thread, in this order:
 *   open     start everything (children, links, files); the job is
 *            wt_sup_job(sup). 0, or -1 after wt_sup_error().
 *   poll     wait a little (at most ~10 ms of wall time; in process: one
 *            control cycle) and report the newest controller status in *st.
 *            1: *st is a new status (every status, in order: a transport with a
 *            queue returns them one per call); 0: nothing new; -1: the link
 *            failed (after wt_sup_error or wt_sup_lost).
 *   send     a supervisor command with the supervisor's sequence number; the
 *            controller acknowledges it in st->ack. START carries the job.
 *            0, or -1 (nothing sent; the supervisor retries on the next status).
 *   inject   optional (NULL: the transport cannot): a disturbance in the
 *            simulator at the controller time of the call.
 *   finish   after the end: collect the last messages, stop the children, put
 *            every cycle's record into the run's log (wt_sup_record) and the
 *            transport's own counts into the summary (wt_sup_summary). 0 or -1.
 *   close    free everything (also after a failed open or finish).
 * Facts the transport learns on the way it reports through the wt_sup_*
 * functions below (a fault text, a dead child, a record).
 */
#ifndef WT_HOST_RUN_TRANSPORT_H
#define WT_HOST_RUN_TRANSPORT_H

#include <stddef.h>
#include <stdint.h>

#include "run.h"

typedef struct wt_sup wt_sup;

typedef enum { WT_SUP_ENABLE = 0, WT_SUP_START, WT_SUP_STOP, WT_SUP_QUICK_STOP } wt_sup_cmd;

/* The controller's status as the supervisor needs it. */
typedef struct {
    wt_ctl_state_id state;
    wt_ctl_phase phase;
    wt_ctl_reason reason;      /* the controller's last reason (kept until the next) */
    char reason_text[384];     /* its text (wt_reason.h), or the transport's refusal text */
    double t_s;                /* controller time, s (the clock the time limit and --duration use) */
    double s_m, length_m;      /* progress along the seam */
    uint64_t overruns;         /* cycles that missed their deadline, so far */
    uint32_t ack;              /* seq of the last supervisor command handled (executed or refused) */
    uint8_t can_enable;        /* the controller can be enabled now (it has a sensor sample) */
} wt_sup_status;

typedef struct wt_transport {
    const char *name;          /* --transport NAME */
    const char *summary;       /* one line for --help */
    double first_status_s;     /* the controller must report within this (wall s); 0: no limit */
    double silence_s;          /* ... and never be silent longer; 0: no limit */
    int reach_by_controller;   /* 1: the controller process checks the job's reach and refuses over
                                  its status; the supervisor does not check first */
    int log_live;              /* 1: the transport writes --log FILE itself, live */
    int out_lcmlog_live;       /* 1: ... and --out DIR/run.lcmlog */
    int seam_sensor;           /* 1: it simulates the actual part and the seam sensor (--sensor, --workpiece) */
    int (*open)(wt_sup *s, void **tr);
    int (*poll)(void *tr, wt_sup_status *st);
    int (*send)(void *tr, wt_sup_cmd cmd, uint32_t seq);
    int (*inject)(void *tr, const wt_inject *in);
    int (*finish)(void *tr);
    void (*close)(void *tr);
} wt_transport;

/* The table (transports.c), NULL-terminated; the first is the default. */
extern const wt_transport *const wt_transports[];
const wt_transport *wt_transport_find(const char *name);

/* The supervisor's sequence numbers against a transport's own (LCM's link
 * seq, CAN's 8-bit CommandSeq), for the last WT_SEQMAP commands sent: the
 * controller acknowledges in the transport's numbers. */
#define WT_SEQMAP 16
typedef struct {
    int64_t theirs[WT_SEQMAP];
    uint32_t ours[WT_SEQMAP];
    unsigned n;
} wt_seqmap;
void wt_seqmap_add(wt_seqmap *m, int64_t theirs, uint32_t ours);
/* The supervisor's number of the newest command sent as `theirs`, or keep. */
uint32_t wt_seqmap_ours(const wt_seqmap *m, int64_t theirs, uint32_t keep);

/* ---- what a transport may ask the supervisor ---- */
const wt_robot_desc *wt_sup_robot(const wt_sup *s);
const wt_run_opts *wt_sup_opts(const wt_sup *s);
wt_host_job *wt_sup_job(const wt_sup *s);
/* A controller's reason as text with its units, tolerances and what to change
 * (proto/common/wt_reason.h wt_reason_text_units), for a controller in another
 * process configured from this run's options: joint 0-based (-1 none), value
 * as the status carries it, the tracking errors of that status (m, rad; NAN
 * where the transport does not carry them). */
void wt_sup_reason_text(const wt_sup *s, wt_ctl_reason reason, int joint, double value, double err_pos_m,
                        double err_rot_rad, char *buf, size_t n);
/* A fault text for the summary (de-duplicated, at most WT_RUN_MAX_FAULTS). */
void wt_sup_note_fault(wt_sup *s, const char *text);
/* The supervisor itself failed (socket, files, memory): the run ends "error". */
void wt_sup_error(wt_sup *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The controller refused the job before START (a job transfer's verdict):
 * the run ends "refused" with this reason. */
void wt_sup_refused(wt_sup *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A child is gone: the controller (the run ends "fault" with text as the
 * reason) or the plant (the controller must fault within 15 s, else the run
 * ends "fault" saying so). The text is also noted as a fault. */
typedef enum { WT_SUP_CONTROLLER = 0, WT_SUP_PLANT } wt_sup_who;
void wt_sup_lost(wt_sup *s, wt_sup_who who, const char *text);
/* One cycle's record into the run's log. 0, or -1 (out of memory: error noted). */
int wt_sup_record(wt_sup *s, const wt_run_rec *rec);
/* The run's summary (the transport adds what only it measured: deadline misses). */
wt_run_summary *wt_sup_summary(wt_sup *s);
/* A line on stderr unless --quiet ("weldtrack run: ..."). */
void wt_sup_say(const wt_sup *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif
