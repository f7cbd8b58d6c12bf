#!/bin/bash
# weldtrack robot --from-urdf: the committed UR5-like and KUKA-class URDFs
# convert to valid robot files (joints named as in the URDF, limits, inertials,
# motors commented), --tool moves the TCP, the converted UR5-like welds once
# its drives are filled in, bad input exits 2 naming the problem.
# (FK and dynamics against KDL's own tree: tests/unit/test_urdf_kdl.cpp.)
set -u
. "$(dirname "$0")/lib.sh"
W=$WELDTRACK
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
U=$ROOT/robots/urdf
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

expect_exit 0 "$W" robot --from-urdf --help
"$W" robot --from-urdf "$U/ur5_like.urdf" --base base_link --tip tool0 > "$tmp/ur5.robot"
"$W" robot --from-urdf "$U/kuka_class.urdf" --base base_link --tip tool0 > "$tmp/kuka.robot"
expect_exit 0 "$W" robot --robot-file "$tmp/ur5.robot"
expect_exit 0 "$W" robot --robot-file "$tmp/kuka.robot"
expect_out "joint revolute shoulder_pan_joint" cat "$tmp/ur5.robot"
expect_out "# motor " cat "$tmp/ur5.robot"
expect_out "continuous in the URDF" cat "$tmp/ur5.robot"
expect_out "limits -2.7 0.61" cat "$tmp/kuka.robot"
expect_out "frozen at q = 0" cat "$tmp/kuka.robot"
expect_out "finger_joint" cat "$tmp/kuka.robot"
# --tool: a 0.1 m TCP along the flange's z moves the home TCP by 0.1 m
"$W" robot --from-urdf "$U/ur5_like.urdf" --base base_link --tip tool0 --tool 0,0,0.1,0,0,0 > "$tmp/ur5t.robot"
"$W" robot --robot-file "$tmp/ur5.robot" --q 0.3,-1.2,1.0,-0.5,1.2,0.4 --json > "$tmp/a.json"
"$W" robot --robot-file "$tmp/ur5t.robot" --q 0.3,-1.2,1.0,-0.5,1.2,0.4 --json > "$tmp/b.json"
check "--tool moves the TCP by 0.1 m along the tool's z" python3 - "$tmp/a.json" "$tmp/b.json" <<'PY'
import json, math, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
r = a["tcp_rotvec"]; th = math.sqrt(sum(x * x for x in r))
k = [x / th for x in r] if th > 0 else [0, 0, 1]
c, s, C = math.cos(th), math.sin(th), 1 - math.cos(th)
z = [k[0] * k[2] * C + k[1] * s, k[1] * k[2] * C - k[0] * s, c + k[2] * k[2] * C]   # the third column
pa, pb = a["tcp_position"], b["tcp_position"]
assert all(abs(pb[i] - (pa[i] + 0.1 * z[i])) < 2e-6 for i in range(3)), (pa, pb, z)
assert max(abs(x - y) for x, y in zip(a["tcp_rotvec"], b["tcp_rotvec"])) < 1e-6
PY
# the drives filled in: the converted arm welds
sed -E 's/^  # (motor|friction|rotor_inertia|supply|encoder) /  \1 /' "$tmp/ur5.robot" > "$tmp/ur5m.robot"
sed -i 's/^# torch_mass 0 /torch_mass 1.0 /' "$tmp/ur5m.robot"
printf 'work_origin 0.45 0.1 0.1  0 0 0\n' >> "$tmp/ur5m.robot"
"$W" run --robot-file "$tmp/ur5m.robot" --seam "line A=0,0,0 B=0.02,0,0" --speed 0.01 --quiet --json > "$tmp/run.json"
check "the converted UR5-like, drives filled in, welds a line" python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["status"]=="completed" and d["pos_err_max_m"]<2e-4, d' "$tmp/run.json"
# refusals
expect_exit 2 "$W" robot --from-urdf "$U/ur5_like.urdf" --base base_link
expect_err "--tip nope: no such link" "$W" robot --from-urdf "$U/ur5_like.urdf" --base base_link --tip nope
expect_err "is not below link tool0" "$W" robot --from-urdf "$U/ur5_like.urdf" --base tool0 --tip base_link
expect_err "--tool '1,2': " "$W" robot --from-urdf "$U/ur5_like.urdf" --base base_link --tip tool0 --tool 1,2
printf '<robot name="r"><link name="a"/></robot' > "$tmp/bad.urdf"
expect_err "not a valid URDF" "$W" robot --from-urdf "$tmp/bad.urdf" --base a --tip a
expect_err "cannot open" "$W" robot --from-urdf "$tmp/none.urdf" --base a --tip b
finish
