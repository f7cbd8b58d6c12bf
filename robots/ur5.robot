# ur5 — six-axis arm with the published UR5 DH parameters and link masses and
# centres of mass (Universal Robots, "DH parameters for calculations of
# kinematics and dynamics"). Link inertias are thin-cylinder estimates.
# The welding torch (2.0 kg) outweighs the wire payload (0.3 kg).
robot ur5
gravity 0 0 -9.81
task pose
tool 0 0 0.12  0 0 0
work_origin 0.45 0.1 0.1  0 0 0
torch_mass 2.0
# the torch is axisymmetric, but the preset keeps the spin fixed (tool x
# along the travel: the reference numbers of the tests); --torch "spin=free"
# lets the spin planner choose it (issue 18)
tool_symmetric 0
torch_com 0 0 0.06
torch_inertia 0.004 0.004 0.001 0 0 0
payload_mass 0.3
payload_com 0 0 0.1
payload_inertia 0 0 0 0 0 0

joint revolute shoulder_pan
  dh 0 pi/2 0.089159 0
  limits -2*pi 2*pi
  vel_max 3.14
  home 0
  mass 3.7
  com 0 -0.02561 0.00193
  inertia 0.010267 0.010267 0.00666 0 0 0
  motor 0.35 0.0006 0.125 0.125 101
  friction 2.0 0.8
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute shoulder_lift
  dh -0.425 0 0 0
  limits -2*pi 2*pi
  vel_max 3.14
  home -1.5708
  mass 8.393
  com 0.2125 0 0.11336
  inertia 0.0151 0.2269 0.2269 0 0 0
  motor 0.35 0.0006 0.125 0.125 101
  friction 2.0 0.8
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute elbow
  dh -0.39225 0 0 0
  limits -2*pi 2*pi
  vel_max 3.14
  home 1.5708
  mass 2.275
  com 0.15 0 0.0265
  inertia 0.0041 0.0494 0.0494 0 0 0
  motor 0.35 0.0006 0.125 0.125 101
  friction 1.5 0.6
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute wrist_1
  dh 0 pi/2 0.10915 0
  limits -2*pi 2*pi
  vel_max 3.14
  home -1.5708
  mass 1.219
  com 0 -0.0018 0.01634
  inertia 0.0011 0.0011 0.00089 0 0 0
  motor 0.5 0.0006 0.07 0.07 101
  friction 0.6 0.3
  rotor_inertia 1e-5
  supply 48
  encoder 4096

joint revolute wrist_2
  dh 0 -pi/2 0.09465 0
  limits -2*pi 2*pi
  vel_max 3.14
  home -1.5708
  mass 1.219
  com 0 0.0018 0.01634
  inertia 0.0011 0.0011 0.00089 0 0 0
  motor 0.5 0.0006 0.07 0.07 101
  friction 0.6 0.3
  rotor_inertia 1e-5
  supply 48
  encoder 4096

joint revolute wrist_3
  dh 0 0 0.0823 0
  limits -2*pi 2*pi
  vel_max 3.14
  home 0
  mass 0.1879
  com 0 0 -0.001159
  inertia 0.000132 0.000132 0.000192 0 0 0
  motor 0.5 0.0006 0.07 0.07 101
  friction 0.6 0.3
  rotor_inertia 1e-5
  supply 48
  encoder 4096
