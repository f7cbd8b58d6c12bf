/*
 * netns.h — a private network namespace for a run over LCM: this process
 * (and the children it starts afterwards) gets a network of its own whose
 * only interface is a loopback with multicast routed to it, so the run can
 * never reach or disturb another machine or another run.
 *
 * As root: unshare(CLONE_NEWNET); otherwise an unprivileged user namespace
 * with it (uid/gid mapped to themselves). Then `ip link set lo up multicast
 * on; ip route add 224.0.0.0/4 dev lo`, done with ioctls. Linux only.
 */
#ifndef WT_HOST_RUN_NETNS_H
#define WT_HOST_RUN_NETNS_H

#include <stddef.h>

/* 0: this process is in a new network namespace; -1 with the reason in why
 * (the caller then says so and uses this machine's network with TTL 0). */
int wt_private_netns(char *why, size_t n);

#endif
