# rr_planar — the paper's Figure 5: a two-link planar arm in the vertical
# x-y plane (gravity along -y).  x = l1 cos q1 + l2 cos(q1+q2), y = l1 sin q1 + l2 sin(q1+q2).
robot rr_planar
gravity 0 -9.81 0
task x y
work_origin 0.45 0.2 0  0 0 0
torch_mass 2.0
torch_com 0 0 0
torch_inertia 0.002 0.002 0.002 0 0 0
payload_mass 0.2
payload_com 0 0 0
payload_inertia 0 0 0 0 0 0

joint revolute q1
  dh 0.4 0 0 0
  limits -pi pi
  vel_max 3.0
  home 0.3
  mass 3.0
  com -0.2 0 0
  inertia 0.002 0.04 0.04 0 0 0
  motor 0.6 0.0008 0.1 0.1 50
  friction 0.5 0.2
  rotor_inertia 4e-5
  supply 48
  encoder 4096

joint revolute q2
  dh 0.3 0 0 0
  limits -2.8 2.8
  vel_max 3.0
  home 1.2
  mass 2.0
  com -0.15 0 0
  inertia 0.001 0.015 0.015 0 0 0
  motor 0.6 0.0008 0.1 0.1 50
  friction 0.3 0.1
  rotor_inertia 4e-5
  supply 48
  encoder 4096
