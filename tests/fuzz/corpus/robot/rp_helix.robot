# rp_helix — the paper's Figure 3: a two-axis helical welding robot. Joint 1
# turns the torch arm about the pipe (helix) axis, world y; joint 2 slides it
# along that axis. The torch sits on an arm of radius 0.05 m (the pipe radius
# it is set up for).  TCP = (0.05 cos q1, q2, -0.05 sin q1).
robot rp_helix
gravity 0 0 -9.81
task x y z
base 0 0 0  -pi/2 0 0
work_origin 0 0 0  0 0 0
torch_mass 1.5
torch_com 0 0 0
torch_inertia 0.001 0.001 0.001 0 0 0
payload_mass 0.1
payload_com 0 0 0
payload_inertia 0 0 0 0 0 0

joint revolute turn
  dh 0 0 0 0
  limits -4*pi 4*pi
  vel_max 3.0
  home 0
  mass 2.0
  com 0 0 0
  inertia 0.004 0.004 0.006 0 0 0
  motor 0.8 0.0012 0.12 0.12 40
  friction 0.3 0.1
  rotor_inertia 6e-5
  supply 48
  encoder 4096

joint prismatic slide
  dh 0.05 0 0 0
  limits -0.2 0.5
  vel_max 0.3
  home 0
  mass 1.0
  com -0.025 0 0
  inertia 0.0003 0.0005 0.0005 0 0 0
  motor 0.8 0.0012 0.12 0.12 628.3185
  friction 10 2
  rotor_inertia 6e-5
  supply 48
  encoder 4096
