# pp_gantry — the paper's Figure 7: a two-axis Cartesian robot. Link 1 moves
# along world y (vertical, gravity along -y), link 2 along x on link 1.
# q1 = y, q2 = x: TCP = (q2, q1, 0).  The base turns DH z0 onto world +y.
# Inertial data: a 6 kg y carriage carrying a 3 kg x slide and a 2.5 kg tool
# (it outweighs the 0.2 kg payload). Drives: 48 V, 200 W-class servos on
# 10 mm lead screws (rotor 2e-5 kg m^2: 7.9 kg reflected); pressing 40 N on an
# edge takes ~0.4 V, holding the y axis ~1.2 V.
robot pp_gantry
gravity 0 -9.81 0
task x y
base 0 0 0  -pi/2 0 0
work_origin 0 0.25 0  0 0 0
torch_mass 2.5
torch_com 0 0 0
torch_inertia 0.003 0.003 0.003 0 0 0
payload_mass 0.2
payload_com 0 0 0
payload_inertia 0 0 0 0 0 0

joint prismatic y
  dh 0 pi/2 0 pi/2
  limits 0.0 0.8
  vel_max 0.5
  home 0.4
  mass 6.0
  com 0 0 0
  inertia 0.1 0.1 0.1 0 0 0
  motor 0.8 0.0012 0.12 0.12 628.3185
  friction 20 4
  rotor_inertia 2e-5
  supply 48
  encoder 4096

joint prismatic x
  dh 0 0 0 0
  limits -0.5 0.5
  vel_max 0.5
  home 0
  mass 3.0
  com 0 0 0
  inertia 0.03 0.03 0.03 0 0 0
  motor 0.8 0.0012 0.12 0.12 628.3185
  friction 20 4
  rotor_inertia 2e-5
  supply 48
  encoder 4096
