#!/bin/sh
# netns-run.sh CMD [ARG...] — run CMD in a private network namespace whose only
# interface is a loopback with multicast routed to it, so LCM's UDP multicast
# (udpm://239.255.76.67:7667?ttl=0) works between the processes CMD starts and
# can never leave the machine (there is no other interface to leave by).
#
#   unshare -n                       new network namespace (root, or an
#                                    unprivileged user namespace: -r)
#   ip link set lo up / multicast on
#   ip route add 224.0.0.0/4 dev lo  multicast goes to loopback
#
# Exit: CMD's status; 1 with a message if the namespace cannot be made (no
# unshare, not permitted: tests that need it then fail, they do not skip).
set -eu
[ $# -ge 1 ] || { echo "usage: $0 CMD [ARG...]" >&2; exit 2; }

if [ "${WT_IN_NETNS:-}" = 1 ]; then exec "$@"; fi   # already inside

setup='ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo'
command -v unshare >/dev/null 2>&1 || { echo "netns-run: unshare not found (util-linux)" >&2; exit 1; }
command -v ip >/dev/null 2>&1 || { echo "netns-run: ip not found (iproute2)" >&2; exit 1; }

if [ "$(id -u)" -eq 0 ]; then flags="-n"; else flags="-r -n"; fi
# shellcheck disable=SC2086
if ! unshare $flags true 2>/dev/null; then
  echo "netns-run: cannot create a network namespace (unshare $flags not permitted here:" \
       "run as root, or enable unprivileged user namespaces); refusing to run LCM multicast" \
       "on the host's network" >&2
  exit 1
fi
# shellcheck disable=SC2086
exec unshare $flags sh -c "$setup && WT_IN_NETNS=1 exec \"\$@\"" netns-run "$@"
