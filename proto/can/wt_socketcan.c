/* wt_socketcan.c — see wt_socketcan.h. The only file with Linux CAN headers. */
#include "wt_socketcan.h"

#include "wt_clock.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

int wt_can_fd_len_valid(unsigned len)
{
    if (len <= 8u) return 1;
    switch (len) {
    case 12u: case 16u: case 20u: case 24u: case 32u: case 48u: case 64u: return 1;
    default: return 0;
    }
}

static uint32_t sat_inc(uint32_t v) { return v == UINT32_MAX ? v : v + 1u; }

static int64_t now_ns(void) { return (int64_t)wt_mono_ns(); }

/* A raw socket on ifname with these receive filters (before bind, so no
 * foreign frame slips in between), error frames on. The fd, or -errno. */
static int open_socket(const char *ifname, int fd_mode, const struct can_filter *flt, int nflt)
{
    const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return -errno;
    int err = 0;
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, ifname, strlen(ifname));
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) { err = errno == ENODEV ? -ENODEV : -errno; goto fail; }
    const int ifindex = ifr.ifr_ifindex;
    if (fd_mode) {
        if (ioctl(fd, SIOCGIFMTU, &ifr) < 0) { err = -errno; goto fail; }
        if (ifr.ifr_mtu != (int)CANFD_MTU) { err = -EOPNOTSUPP; goto fail; }
        const int on = 1;
        if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) { err = -errno; goto fail; }
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nflt ? flt : NULL, (socklen_t)(sizeof flt[0] * (size_t)nflt)) < 0) {
        err = -errno;
        goto fail;
    }
    /* Every error class except lost arbitration (normal on a busy bus). */
    const can_err_mask_t emask = CAN_ERR_MASK & ~(can_err_mask_t)CAN_ERR_LOSTARB;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &emask, sizeof emask) < 0) { err = -errno; goto fail; }
    const int on = 1;
    (void)setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on); /* best effort: counter stays 0 */
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) { err = -errno; goto fail; }
    return fd;
fail:
    close(fd);
    return err;
}

static int open_args_ok(wt_socketcan *s, const char *ifname, int fd_mode)
{
    memset(s, 0, sizeof *s);
    s->fd = -1;
    s->send_retries = 4;
    s->retry_wait_us = 100;
    return ifname && ifname[0] && strlen(ifname) < IFNAMSIZ && (fd_mode == 0 || fd_mode == 1);
}

int wt_socketcan_open(wt_socketcan *s, const char *ifname, int fd_mode, const wt_socketcan_rx_cfg *rx, int n_rx)
{
    if (!s) return -EINVAL;
    if (!open_args_ok(s, ifname, fd_mode) || n_rx < 0 || n_rx > WT_SOCKETCAN_MAX_RX || (n_rx > 0 && !rx)) return -EINVAL;
    for (int i = 0; i < n_rx; ++i) {
        if (rx[i].id > CAN_SFF_MASK || wt_e2e_cfg_check(&rx[i].e2e) != WT_OK) return -EINVAL;
        if (!fd_mode && rx[i].e2e.length > CAN_MAX_DLEN) return -EINVAL;
        for (int k = 0; k < i; ++k)
            if (rx[k].id == rx[i].id) return -EINVAL;
    }
    /* exact standard data frames only: EFF and RTR are part of the mask */
    struct can_filter flt[WT_SOCKETCAN_MAX_RX];
    memset(flt, 0, sizeof flt);
    for (int i = 0; i < n_rx; ++i) {
        flt[i].can_id = rx[i].id;
        flt[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    const int fd = open_socket(ifname, fd_mode, flt, n_rx);
    if (fd < 0) return fd;
    s->fd = fd;
    s->fd_mode = fd_mode;
    s->n_rx = n_rx;
    for (int i = 0; i < n_rx; ++i) {
        s->rx_cfg[i] = rx[i];
        (void)wt_e2e_rx_init(&s->rx[i]);
    }
    return 0;
}

int wt_socketcan_open_monitor(wt_socketcan *s, const char *ifname, int fd_mode)
{
    if (!s) return -EINVAL;
    if (!open_args_ok(s, ifname, fd_mode)) return -EINVAL;
    const struct can_filter all = { 0, CAN_EFF_FLAG | CAN_RTR_FLAG }; /* every standard data frame */
    const int fd = open_socket(ifname, fd_mode, &all, 1);
    if (fd < 0) return fd;
    s->fd = fd;
    s->fd_mode = fd_mode;
    s->monitor = 1;
    return 0;
}

void wt_socketcan_close(wt_socketcan *s)
{
    if (!s) return;
    if (s->fd >= 0) close(s->fd);
    s->fd = -1;
}

int wt_socketcan_send(wt_socketcan *s, const wt_can_frame *f)
{
    if (!s || !f || s->fd < 0 || f->id > CAN_SFF_MASK || (f->flags & ~(WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS)))
        return -EINVAL;
    struct canfd_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id;
    size_t mtu;
    if (f->flags & WT_CAN_FLAG_FD) {
        if (!s->fd_mode) return -EOPNOTSUPP;
        if (!wt_can_fd_len_valid(f->len)) return -EINVAL;
        cf.flags = (f->flags & WT_CAN_FLAG_BRS) ? CANFD_BRS : 0;
        mtu = CANFD_MTU;
    } else {
        if (f->len > CAN_MAX_DLEN || (f->flags & WT_CAN_FLAG_BRS)) return -EINVAL;
        mtu = CAN_MTU; /* struct can_frame is a prefix of canfd_frame */
    }
    cf.len = f->len;
    memcpy(cf.data, f->data, f->len);

    for (int attempt = 0;; ++attempt) {
        const ssize_t n = write(s->fd, &cf, mtu);
        if (n == (ssize_t)mtu) return 0;
        if (n >= 0) return -EIO; /* a raw CAN socket writes whole frames */
        const int e = errno;
        if (e == EINTR) continue;
        if ((e != EAGAIN && e != ENOBUFS) || attempt >= s->send_retries) return -e;
        s->tx_retries = sat_inc(s->tx_retries);
        const long us = s->retry_wait_us < 0 ? 0L : s->retry_wait_us > 999999 ? 999999L : (long)s->retry_wait_us;
        const struct timespec w = { 0, us * 1000L };
        nanosleep(&w, NULL);
    }
}

static void decode_error(wt_can_fault *ft, const struct canfd_frame *cf)
{
    const canid_t id = cf->can_id;
    uint32_t seen = 0;
    ft->error_frames = sat_inc(ft->error_frames);
    if (id & CAN_ERR_TX_TIMEOUT) seen |= WT_CAN_FAULT_TX_TIMEOUT;
    if (id & CAN_ERR_CRTL) {
        const uint8_t c = cf->data[1];
        if (c & (CAN_ERR_CRTL_RX_OVERFLOW)) seen |= WT_CAN_FAULT_RX_OVERFLOW;
        if (c & (CAN_ERR_CRTL_TX_OVERFLOW)) seen |= WT_CAN_FAULT_TX_OVERFLOW;
        if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
            seen |= WT_CAN_FAULT_ERROR_WARNING;
            ft->active |= WT_CAN_FAULT_ERROR_WARNING;
        }
        if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
            seen |= WT_CAN_FAULT_ERROR_PASSIVE;
            ft->active |= WT_CAN_FAULT_ERROR_PASSIVE;
        }
        if (c & CAN_ERR_CRTL_ACTIVE) ft->active &= ~(WT_CAN_FAULT_ERROR_PASSIVE | WT_CAN_FAULT_ERROR_WARNING);
    }
    if (id & CAN_ERR_PROT) seen |= WT_CAN_FAULT_PROTOCOL;
    if (id & CAN_ERR_TRX) seen |= WT_CAN_FAULT_TRANSCEIVER;
    if (id & CAN_ERR_ACK) seen |= WT_CAN_FAULT_NO_ACK;
    if (id & CAN_ERR_BUSERROR) seen |= WT_CAN_FAULT_BUS_ERROR;
    if (id & CAN_ERR_BUSOFF) {
        seen |= WT_CAN_FAULT_BUS_OFF;
        ft->active |= WT_CAN_FAULT_BUS_OFF;
    }
    if (id & CAN_ERR_RESTARTED) {
        seen |= WT_CAN_FAULT_RESTARTED;
        ft->active &= ~(WT_CAN_FAULT_BUS_OFF | WT_CAN_FAULT_ERROR_PASSIVE | WT_CAN_FAULT_ERROR_WARNING);
    }
    if (id & CAN_ERR_CNT) {
        ft->tx_errors = cf->data[6];
        ft->rx_errors = cf->data[7];
    }
    ft->latched |= seen;
}

/* One non-blocking read. 1: a data frame of entry *idx; 0: consumed
 * something else (error frame, foreign); -EAGAIN: queue empty; < 0 error. */
static int read_one(wt_socketcan *s, wt_can_frame *f, wt_e2e_result *result, int *idx)
{
    struct canfd_frame cf;
    struct iovec iov = { &cf, sizeof cf };
    union {
        char buf[CMSG_SPACE(sizeof(uint32_t))];
        struct cmsghdr align;
    } ctrl;
    struct msghdr msg;
    memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl.buf;
    msg.msg_controllen = sizeof ctrl.buf;
    const ssize_t n = recvmsg(s->fd, &msg, MSG_DONTWAIT);
    if (n < 0) return errno == EWOULDBLOCK ? -EAGAIN : -errno;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
            uint32_t dropped;
            memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
            if (dropped != s->fault.rx_dropped) {
                s->fault.rx_dropped = dropped;
                s->fault.latched |= WT_CAN_FAULT_RX_OVERFLOW;
            }
        }
    }
    if (n != (ssize_t)CAN_MTU && n != (ssize_t)CANFD_MTU) {
        s->foreign = sat_inc(s->foreign);
        return 0;
    }
    if (cf.can_id & CAN_ERR_FLAG) {
        decode_error(&s->fault, &cf);
        return 0;
    }
    const int fd_frame = n == (ssize_t)CANFD_MTU;
    if ((cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) || cf.len > (fd_frame ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) {
        s->foreign = sat_inc(s->foreign);
        return 0;
    }
    const uint16_t id = (uint16_t)(cf.can_id & CAN_SFF_MASK);
    int i = 0;
    while (i < s->n_rx && s->rx_cfg[i].id != id) ++i;
    if (i == s->n_rx && !s->monitor) {
        s->foreign = sat_inc(s->foreign);
        return 0;
    }
    f->id = id;
    f->len = cf.len;
    f->flags = fd_frame ? (uint8_t)(WT_CAN_FLAG_FD | ((cf.flags & CANFD_BRS) ? WT_CAN_FLAG_BRS : 0)) : 0;
    memset(f->data, 0, sizeof f->data);
    memcpy(f->data, cf.data, cf.len);
    if (s->monitor) { /* a bus log's view: every frame as it is, no E2E */
        *result = WT_E2E_OK;
        *idx = -1;
        return 1;
    }
    if (wt_e2e_check(&s->rx_cfg[i].e2e, &s->rx[i], f->data, f->len, result) != WT_OK) return -EINVAL;
    *idx = i;
    return 1;
}

int wt_socketcan_recv(wt_socketcan *s, wt_can_frame *f, wt_e2e_result *result, int timeout_ms)
{
    if (!s || !f || !result || s->fd < 0 || timeout_ms < 0) return -EINVAL;
    const int64_t deadline = now_ns() + (int64_t)timeout_ms * 1000000;
    for (unsigned consumed = 0;;) {
        int idx = -1;
        const int r = read_one(s, f, result, &idx);
        if (r == 1) return idx;
        if (r == 0) { /* an error frame or a foreign one: a flood must not outlive the deadline */
            if (++consumed % 64u == 0u && now_ns() >= deadline) return -EAGAIN;
            continue;
        }
        if (r != -EAGAIN) return r;
        const int64_t left_ns = deadline - now_ns();
        if (left_ns <= 0) return -EAGAIN;
        struct pollfd p = { s->fd, POLLIN, 0 };
        const int pr = poll(&p, 1, (int)((left_ns + 999999) / 1000000));
        if (pr < 0 && errno != EINTR) return -errno;
    }
}

int wt_socketcan_recv_raw(wt_socketcan *s, wt_can_frame *f, int timeout_ms)
{
    if (!s || !s->monitor) return -EINVAL;
    wt_e2e_result r;
    const int rc = wt_socketcan_recv(s, f, &r, timeout_ms);
    return rc == -1 ? 0 : rc;
}

int wt_socketcan_fault(const wt_socketcan *s, wt_can_fault *out)
{
    if (!s || !out) return -EINVAL;
    *out = s->fault;
    return 0;
}

int wt_socketcan_clear_fault(wt_socketcan *s)
{
    if (!s) return -EINVAL;
    s->fault.latched = 0;
    s->fault.error_frames = 0; /* rx_dropped is the kernel's running count: kept */
    return 0;
}

const wt_e2e_rx *wt_socketcan_rx_state(const wt_socketcan *s, int i)
{
    if (!s || i < 0 || i >= s->n_rx) return NULL;
    return &s->rx[i];
}

int wt_socketcan_rx_reset(wt_socketcan *s, int i)
{
    if (!s || i < 0 || i >= s->n_rx) return -EINVAL;
    return wt_e2e_rx_reset(&s->rx[i]) == WT_OK ? 0 : -EINVAL;
}

int wt_socketcan_rx_missed(wt_socketcan *s, int i)
{
    if (!s || i < 0 || i >= s->n_rx) return -EINVAL;
    return wt_e2e_rx_missed(&s->rx_cfg[i].e2e, &s->rx[i]) == WT_OK ? 0 : -EINVAL;
}

int wt_socketcan_send_error(wt_socketcan *s, uint32_t what)
{
    if (!s || s->fd < 0) return -EINVAL;
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.len = CAN_ERR_DLC;
    if (what == WT_CAN_FAULT_BUS_OFF) {
        cf.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
    } else if (what == WT_CAN_FAULT_ERROR_PASSIVE) {
        cf.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
        cf.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
    } else if (what == WT_CAN_FAULT_ERROR_WARNING) {
        cf.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
        cf.data[1] = CAN_ERR_CRTL_TX_WARNING;
    } else {
        return -EINVAL;
    }
    for (;;) {
        const ssize_t n = write(s->fd, &cf, CAN_MTU);
        if (n == (ssize_t)CAN_MTU) return 0;
        if (n >= 0) return -EIO;
        if (errno != EINTR) return -errno;
    }
}

int wt_socketcan_fileno(const wt_socketcan *s) { return s ? s->fd : -1; }
