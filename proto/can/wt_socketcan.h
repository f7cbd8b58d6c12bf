/*
 * wt_socketcan.h — a Linux SocketCAN raw socket for the weldtrack protocol:
 * classic CAN and CAN FD, non-blocking, kernel receive filters for our IDs,
 * error frames decoded into a latched fault, and E2E checking of every
 * received frame (firmware/wt_e2e.h). The building block of the SocketCAN
 * HAL back end: the lead's ops table wraps open/close/send/recv/fault.
 *
 * This header includes no OS header; the Linux ones (<linux/can.h>,
 * <linux/can/raw.h>, <linux/can/error.h>, sockets) stay in wt_socketcan.c.
 *
 * Receive path (wt_socketcan_recv), per frame the kernel delivers:
 *   - error frame (CAN_ERR_FLAG): decoded into the fault state, consumed;
 *   - a data frame of a configured ID (the kernel filter passes nothing else;
 *     extended and remote frames never match): E2E-checked against that ID's
 *     wt_e2e_cfg and state, returned with its classification. The caller
 *     applies it only if wt_e2e_usable(result).
 *   - anything else (cannot pass the filter; counted in `foreign`) is dropped.
 * The per-ID wt_e2e_rx state (watchdog: `tripped` after K bad frames in a
 * row) is readable with wt_socketcan_rx_state.
 *
 * Faults: error frames set bits of wt_can_fault.latched, which stay set
 * until wt_socketcan_clear_fault; `active` follows the controller (bus-off
 * until "restarted", error-passive/warning until "back to error-active").
 * Bus-off and error-passive are the faults a controller must react to
 * (WT_CAN_FAULT_SEVERE); the rest are diagnostics. A socket receive-queue
 * overflow (SO_RXQ_OVFL) latches WT_CAN_FAULT_RX_OVERFLOW and counts in
 * rx_dropped.
 *
 * Errors are negative errno: -EINVAL (argument), -ENODEV (no such
 * interface), -EAFNOSUPPORT (kernel without CAN), -EOPNOTSUPP (FD asked on a
 * classic interface, or an FD frame on a classic socket), -EAGAIN (no frame
 * within the timeout; send: the queue stayed full through every retry),
 * -ENOBUFS (send: the device queue stayed full), others from the kernel.
 *
 * Time bounds: recv returns by its deadline (timeout_ms, measured on
 * CLOCK_MONOTONIC) plus one system call; send makes at most
 * 1 + s->send_retries write attempts with s->retry_wait_us sleeps between
 * (defaults 4 × 100 µs: < 1 ms with timer slack). Not thread-safe: one
 * thread per wt_socketcan (two sockets on one bus are independent).
 */
#ifndef WT_SOCKETCAN_H
#define WT_SOCKETCAN_H

#include <stdint.h>
#include "wt_e2e.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_CAN_MAX_DATA 64
#define WT_CAN_FLAG_FD 0x01u  /* a CAN FD frame (else classic) */
#define WT_CAN_FLAG_BRS 0x02u /* FD: bit-rate switch in the data phase */

typedef struct {
    uint16_t id;    /* 11-bit standard ID, <= 0x7FF */
    uint8_t len;    /* classic 0..8; FD 0..8, 12, 16, 20, 24, 32, 48, 64 */
    uint8_t flags;  /* WT_CAN_FLAG_* */
    uint8_t data[WT_CAN_MAX_DATA];
} wt_can_frame;

/* One received frame type: its ID and E2E parameters (from the generated
 * database: wt_can_db_msgs[i].id / .e2e). */
typedef struct {
    uint16_t id;
    wt_e2e_cfg e2e;
} wt_socketcan_rx_cfg;

#define WT_SOCKETCAN_MAX_RX 16

#define WT_CAN_FAULT_BUS_OFF 0x0001u       /* controller went bus-off (TEC > 255) */
#define WT_CAN_FAULT_ERROR_PASSIVE 0x0002u /* TX or RX error counter > 127 */
#define WT_CAN_FAULT_ERROR_WARNING 0x0004u /* TX or RX error counter > 95 */
#define WT_CAN_FAULT_RX_OVERFLOW 0x0008u   /* frames lost: controller or socket queue */
#define WT_CAN_FAULT_TX_OVERFLOW 0x0010u   /* controller TX buffer overflow */
#define WT_CAN_FAULT_PROTOCOL 0x0020u      /* bit, stuff, form, CRC error on the wire */
#define WT_CAN_FAULT_NO_ACK 0x0040u        /* nobody acknowledged our frame */
#define WT_CAN_FAULT_TX_TIMEOUT 0x0080u    /* the driver's TX timed out */
#define WT_CAN_FAULT_BUS_ERROR 0x0100u     /* bus error (may flood) */
#define WT_CAN_FAULT_TRANSCEIVER 0x0200u   /* transceiver status */
#define WT_CAN_FAULT_RESTARTED 0x0400u     /* controller restarted after bus-off */
#define WT_CAN_FAULT_SEVERE (WT_CAN_FAULT_BUS_OFF | WT_CAN_FAULT_ERROR_PASSIVE)

typedef struct {
    uint32_t latched;      /* WT_CAN_FAULT_* seen since open or clear */
    uint32_t active;       /* BUS_OFF / ERROR_PASSIVE / ERROR_WARNING now */
    uint32_t error_frames; /* error frames received, saturating */
    uint32_t rx_dropped;   /* frames the kernel dropped for this socket (SO_RXQ_OVFL) */
    uint8_t tx_errors;     /* last reported controller error counters; */
    uint8_t rx_errors;     /*   0 until a driver reports them (CAN_ERR_CNT) */
} wt_can_fault;

/* The socket. Fields are the implementation's; read them through the
 * functions below, except the two send-retry knobs which the caller may set
 * after open. */
typedef struct {
    int fd;
    int fd_mode;
    int n_rx;
    wt_socketcan_rx_cfg rx_cfg[WT_SOCKETCAN_MAX_RX];
    wt_e2e_rx rx[WT_SOCKETCAN_MAX_RX];
    wt_can_fault fault;
    uint32_t foreign;    /* frames of no configured ID, or malformed: dropped */
    uint32_t tx_retries; /* EAGAIN/ENOBUFS retries done */
    int monitor;         /* 1: opened by wt_socketcan_open_monitor */
    int send_retries;    /* retries after the first write, default 4 (<= 0: none) */
    int retry_wait_us;   /* sleep between them, default 100, clamped to 0..999999 */
} wt_socketcan;

/* Open a raw CAN socket on ifname (e.g. "vcan0"), receiving the n_rx frame
 * types in rx (0..WT_SOCKETCAN_MAX_RX; IDs distinct) and error frames.
 * fd_mode 1: CAN FD (the interface must have MTU 72, else -EOPNOTSUPP);
 * 0: classic. On failure *s is left closed (fd = -1). */
int wt_socketcan_open(wt_socketcan *s, const char *ifname, int fd_mode, const wt_socketcan_rx_cfg *rx, int n_rx);

/* A listening socket for every standard data frame on the bus, whatever
 * its ID, without E2E state: a bus log (`weldtrack run --transport can
 * --log FILE`, candump's view). Read with wt_socketcan_recv_raw. Errors as
 * wt_socketcan_open. */
int wt_socketcan_open_monitor(wt_socketcan *s, const char *ifname, int fd_mode);

/* Monitor sockets: the next frame (waiting up to timeout_ms): 0 with *f,
 * -EAGAIN if none came, -EINVAL (not a monitor socket), other -errno. */
int wt_socketcan_recv_raw(wt_socketcan *s, wt_can_frame *f, int timeout_ms);

/* Close (idempotent). */
void wt_socketcan_close(wt_socketcan *s);

/* Send one frame as given (the caller protected it with wt_e2e_protect).
 * 0, or -EINVAL (bad ID/length/flags), -EOPNOTSUPP (FD frame, classic
 * socket), -EAGAIN/-ENOBUFS after the bounded retries, other -errno. */
int wt_socketcan_send(wt_socketcan *s, const wt_can_frame *f);

/* Wait up to timeout_ms (>= 0; 0: only what is queued) for one frame of a
 * configured ID. Returns its index in the rx table (>= 0) with *f filled and
 * *result its E2E classification; -EAGAIN if none came in time; -EINVAL for
 * bad arguments; other -errno from the kernel. Error frames met on the way
 * update the fault state. */
int wt_socketcan_recv(wt_socketcan *s, wt_can_frame *f, wt_e2e_result *result, int timeout_ms);

/* Copy the fault state. 0 or -EINVAL. */
int wt_socketcan_fault(const wt_socketcan *s, wt_can_fault *out);

/* Clear the latched bits and error_frames (active bits and rx_dropped, the
 * kernel's running count, stay). 0 or -EINVAL. */
int wt_socketcan_clear_fault(wt_socketcan *s);

/* The E2E state of rx entry i (watchdog `tripped`, counters), or NULL. */
const wt_e2e_rx *wt_socketcan_rx_state(const wt_socketcan *s, int i);

/* wt_e2e_rx_reset on rx entry i. 0 or -EINVAL. */
int wt_socketcan_rx_reset(wt_socketcan *s, int i);

/* wt_e2e_rx_missed on rx entry i: the caller's deadline for that cyclic
 * frame passed without one (NO_DATA, counted towards its watchdog). 0 or -EINVAL. */
int wt_socketcan_rx_missed(wt_socketcan *s, int i);

/* Fault injection for tests: put the error frame a CAN controller sends
 * when it enters the state `what` (WT_CAN_FAULT_BUS_OFF, _ERROR_PASSIVE or
 * _ERROR_WARNING) on the bus; vcan delivers it to every other socket on the
 * interface, whose receive path decodes it like a real one. 0, -EINVAL
 * (another bit), or -errno from the write. */
int wt_socketcan_send_error(wt_socketcan *s, uint32_t what);

/* The file descriptor, for a caller's own poll() (POLLIN), or -1. */
int wt_socketcan_fileno(const wt_socketcan *s);

/* Valid CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64): 1, else 0. */
int wt_can_fd_len_valid(unsigned len);

#ifdef __cplusplus
}
#endif
#endif
