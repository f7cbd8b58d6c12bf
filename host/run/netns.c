/* netns.c — a private network namespace (netns.h). */
#define _GNU_SOURCE
#include "netns.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

static int write_file(const char *path, const char *text)
{
    const int fd = open(path, O_WRONLY);
    if (fd < 0) return -1;
    const ssize_t n = write(fd, text, strlen(text));
    close(fd);
    return n == (ssize_t)strlen(text) ? 0 : -1;
}

/* Loopback up with multicast, 224.0.0.0/4 routed to it (ip link set lo up
 * multicast on; ip route add 224.0.0.0/4 dev lo). */
static int setup_loopback(char *why, size_t n)
{
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) {
        snprintf(why, n, "socket: %s", strerror(errno));
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "lo");
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
        snprintf(why, n, "lo: %s", strerror(errno));
        close(fd);
        return -1;
    }
    ifr.ifr_flags = (short)(ifr.ifr_flags | IFF_UP | IFF_MULTICAST);
    if (ioctl(fd, SIOCSIFFLAGS, &ifr) < 0) {
        snprintf(why, n, "lo up: %s", strerror(errno));
        close(fd);
        return -1;
    }
    struct rtentry rt;
    memset(&rt, 0, sizeof rt);
    struct sockaddr_in *dst = (struct sockaddr_in *)&rt.rt_dst, *mask = (struct sockaddr_in *)&rt.rt_genmask;
    dst->sin_family = AF_INET;
    dst->sin_addr.s_addr = htonl(0xE0000000u); /* 224.0.0.0 */
    mask->sin_family = AF_INET;
    mask->sin_addr.s_addr = htonl(0xF0000000u); /* /4 */
    rt.rt_flags = RTF_UP;
    rt.rt_dev = ifr.ifr_name;
    if (ioctl(fd, SIOCADDRT, &rt) < 0 && errno != EEXIST) {
        snprintf(why, n, "multicast route: %s", strerror(errno));
        close(fd);
        return -1;
    }
    close(fd);
    return 0;
}

/* 0: this process (and its future children) is in a new network namespace. */
int wt_private_netns(char *why, size_t n)
{
    if (unshare(CLONE_NEWNET) == 0) return setup_loopback(why, n);
    const int e1 = errno;
    const uid_t uid = getuid();
    const gid_t gid = getgid();
    if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) {
        snprintf(why, n, "unshare(CLONE_NEWNET): %s; with a user namespace: %s", strerror(e1), strerror(errno));
        return -1;
    }
    char map[64];
    write_file("/proc/self/setgroups", "deny");
    snprintf(map, sizeof map, "0 %u 1", (unsigned)uid);
    if (write_file("/proc/self/uid_map", map) != 0) {
        snprintf(why, n, "user namespace: uid_map: %s", strerror(errno));
        return -1;
    }
    snprintf(map, sizeof map, "0 %u 1", (unsigned)gid);
    if (write_file("/proc/self/gid_map", map) != 0) {
        snprintf(why, n, "user namespace: gid_map: %s", strerror(errno));
        return -1;
    }
    return setup_loopback(why, n);
}
