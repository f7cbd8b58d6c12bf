/* transports.c — the transports `weldtrack run --transport NAME` knows
 * (transport.h): one row each; the first is the default. */
#include <string.h>

#include "transport.h"

extern const wt_transport wt_transport_inproc, wt_transport_lcm, wt_transport_can;

const wt_transport *const wt_transports[] = {
    &wt_transport_inproc,
    &wt_transport_lcm,
    &wt_transport_can,
    NULL,
};

const wt_transport *wt_transport_find(const char *name)
{
    for (int i = 0; name && wt_transports[i]; ++i)
        if (!strcmp(wt_transports[i]->name, name)) return wt_transports[i];
    return NULL;
}
