/*
 * hal_mydrive.h — a HAL back end of a (made-up) drive controller, the worked
 * example of docs/embedding.md. One `const hal_ops` table plus a context,
 * as every back end of hal/hal.h.
 *
 * Here the "hardware" is a plant model in the same program — DC motors
 * through gears (the robot file's motor constants) driving the arm's rigid
 * body dynamics (M q̈ = τ − c − G, from the firmware library itself),
 * integrated in 10 substeps per period — so the example runs anywhere. On a
 * real drive, read_sensors() reads the encoder counter registers and
 * write_outputs() loads the PWM compare registers; nothing else changes.
 */
#ifndef HAL_MYDRIVE_H
#define HAL_MYDRIVE_H

#include <stdint.h>

#include <hal.h>
#include <wt_ctl.h>

#define MYDRIVE_QUEUE 8

typedef struct {
    const wt_robot *r;
    float period_s;
    uint64_t cycle;                       /* control clock = cycle · period */
    /* the plant */
    wt_dyn_model_f32 dyn;
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], i_A[WT_MAX_JOINTS];
    float u_V[WT_MAX_JOINTS];
    uint8_t brake;
    uint32_t seq;
    /* commands from the application (a cell PLC, a fieldbus …) */
    hal_command queue[MYDRIVE_QUEUE];
    unsigned head, tail;
    /* the latest status the core published */
    wt_ctl_status status;
    uint32_t n_status;
} mydrive;

extern const hal_ops mydrive_ops;

/* Bind to robot r at its home pose, brakes closed. */
int mydrive_init(mydrive *d, const wt_robot *r, float period_s);
/* Queue a command for the next cycles (-1 when the queue is full). */
int mydrive_push(mydrive *d, hal_cmd_kind kind, const wt_job *job);
/* The hardware's side of one period: the motors and the arm move. */
void mydrive_advance(mydrive *d);

#endif
