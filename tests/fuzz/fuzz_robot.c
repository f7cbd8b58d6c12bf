/* libFuzzer target: the robot-file parser (host/robotfile.h). An accepted
 * file is a valid robot whose home pose has a finite forward kinematics; a
 * refused one has a one-line message naming the file. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "robotfile.h"
#include "wt_kin.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n > (1u << 16)) return 0;
    char *t = fuzz_text(data, n);
    wt_robot_desc d;
    char err[512];
    err[0] = '\0';
    if (wt_robotfile_parse(t, "f.robot", &d, err, sizeof err) == 0) {
        FUZZ_ASSERT(wt_robot_validate(&d.robot, NULL) == WT_OK);
        float q[WT_MAX_JOINTS] = { 0 }, T[16];
        for (int i = 0; i < d.robot.n; ++i) q[i] = d.robot.j[i].q_home;
        if (wt_fk_f32(&d.robot, q, T) == WT_OK)
            for (int i = 0; i < 16; ++i) FUZZ_ASSERT(isfinite(T[i]));
    } else {
        FUZZ_ASSERT(strncmp(err, "f.robot:", 8) == 0 && !strchr(err, '\n'));
    }
    free(t);
    return 0;
}
