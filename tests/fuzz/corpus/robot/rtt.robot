# rtt — the paper's Figure 1: a rotary column (phi1), a vertical carriage (L2)
# and a radial arm (S3).  x = -q3 sin q1,  y = q3 cos q1,  z = q2.
# Format: docs/robot-file.md.  SI units: m, rad, kg, s, V, A, N.
# Inertial data: an 8 kg column, a 4 kg carriage, a 2.5 kg radial arm (0.6 m
# tube, COM 0.3 m behind the flange); the 3 kg welding torch hangs 5 cm below
# the flange (frame 3's +y is world down) and outweighs the 0.3 kg of wire.
# Drives: 48 V, 200 W-class servos (R 0.8 ohm, L 1.2 mH, kM = kw = 0.12,
# rotor 2e-5 kg m^2 on the lead screws: 7.9 kg reflected through the 10 mm
# lead; 6e-5 on the 60:1 column drive). Holding the carriage takes ~1 V.
robot rtt
gravity 0 0 -9.81
task x y z
work_origin 0 0.6 0.4  0 0 0
torch_mass 3.0
torch_com 0 0.05 0.02
torch_inertia 0.004 0.0015 0.004 0 0 0
payload_mass 0.3
payload_com 0 0.08 0
payload_inertia 0 0 0 0 0 0

joint revolute phi1
  dh 0 0 0 0                  # a_m alpha_rad d_m theta_rad
  limits -pi pi
  vel_max 2.0
  home 0
  mass 8.0
  com 0 0 0.4
  inertia 0.35 0.35 0.04 0 0 0
  motor 0.8 0.0012 0.12 0.12 60    # R_ohm L_H kM_Nm_per_A kw_V_s_per_rad gear
  friction 0.8 0.3                 # viscous, Coulomb (joint side)
  rotor_inertia 6e-5
  supply 48
  encoder 4096

joint prismatic L2
  dh 0 -pi/2 0 0
  limits 0.05 1.0
  vel_max 0.5
  home 0.4
  mass 4.0
  com 0 0 0
  inertia 0.02 0.02 0.02 0 0 0
  motor 0.8 0.0012 0.12 0.12 628.3185    # 10 mm lead screw: 2*pi/0.01 rad/m
  friction 20 4
  rotor_inertia 2e-5
  supply 48
  encoder 4096

joint prismatic S3
  dh 0 0 0 0
  limits 0.1 1.0
  vel_max 0.5
  home 0.6
  mass 2.5
  com 0 0 -0.3
  inertia 0.06 0.06 0.002 0 0 0
  motor 0.8 0.0012 0.12 0.12 628.3185
  friction 20 4
  rotor_inertia 2e-5
  supply 48
  encoder 4096
