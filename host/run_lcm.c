/* run_lcm.c — `weldtrack run --transport lcm`: the controller and the
 * simulator as two processes over LCM. */
#include "run.h"

#include "cli.h"

int wt_run_lcm(const wt_robot_desc *d, const wt_run_opts *o, wt_host_job *hj, wt_run_log *L, wt_run_summary *s)
{
    (void)d; (void)o; (void)hj; (void)L; (void)s;
    cli_err("run", "--transport lcm: not yet available");
    return -1;
}
