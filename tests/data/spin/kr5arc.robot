# kr5arc — a KUKA-class six-axis arc-welding robot (issue 18 tests; not a
# preset). Kinematics close to a KR 5 arc (reach ≈ 1.4 m: d1 0.40, a1 0.18,
# a2 0.60, a3 0.12, d4 0.62, d6 0.115) and the datasheet's axis limits:
# A1 ±155°, A4 ±165°, A5 ±130°, A6 ±350°; A2, A3 ranges of the real arm
# written about this DH zero. Masses and motors are estimates of that class
# (a lighter arm than the real 127 kg, so the simulated drives of weldtrack's
# 48 V motor model carry it).
# The torch: a 45° swan neck (the torch axis at 45° to the flange axis, TCP
# 0.30 m out), 2.5 kg — so a turn of the torch about its own axis is not A6
# alone, and a spin fixed to the travel direction winds A4 on a closed seam.
robot kr5arc
gravity 0 0 -9.81
task pose
tool 0.16 0 0.30  0 0.7853981633974483 0
work_origin 0.95 0 0.3  0 0 0
torch_mass 2.5
torch_com 0.04 0 0.12
torch_inertia 0.01 0.01 0.002 0 0 0
payload_mass 0.2
payload_com 0 0 0.1
payload_inertia 0 0 0 0 0 0
tool_symmetric 1

joint revolute A1
  dh 0.18 -pi/2 0.40 0
  limits -2.705260 2.705260
  vel_max 2.0
  home 0
  mass 18.0
  com -0.09 0.1 0
  inertia 0.4 0.4 0.3 0 0 0
  motor 0.35 0.0006 0.125 0.125 160
  friction 0.5 0.05
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute A2
  dh 0.60 0 0 -pi/2
  limits -2.617994 1.047198
  vel_max 2.0
  home 0.2
  mass 12.0
  com -0.3 0 0.05
  inertia 0.05 0.5 0.5 0 0 0
  motor 0.35 0.0006 0.125 0.125 160
  friction 0.5 0.05
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute A3
  dh 0.12 -pi/2 0 0
  limits -1.919862 2.705260
  vel_max 2.4
  home -0.2
  mass 8.0
  com -0.06 0 0.05
  inertia 0.1 0.1 0.05 0 0 0
  motor 0.35 0.0006 0.125 0.125 120
  friction 0.5 0.05
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute A4
  dh 0 pi/2 0.62 0
  limits -2.879793 2.879793
  vel_max 4.5
  home 0
  mass 4.0
  com 0 -0.2 0
  inertia 0.04 0.01 0.04 0 0 0
  motor 0.5 0.0006 0.07 0.07 101
  friction 0.5 0.05
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute A5
  dh 0 -pi/2 0 0
  limits -2.268928 2.268928
  vel_max 4.5
  home 0.9
  mass 2.0
  com 0 0 0.02
  inertia 0.004 0.004 0.003 0 0 0
  motor 0.5 0.0006 0.07 0.07 101
  friction 0.5 0.05
  rotor_inertia 3e-5
  supply 48
  encoder 4096

joint revolute A6
  dh 0 0 0.115 0
  limits -6.108652 6.108652
  vel_max 6.0
  home 0
  mass 0.5
  com 0 0 -0.01
  inertia 0.0004 0.0004 0.0005 0 0 0
  motor 0.5 0.0006 0.07 0.07 101
  friction 0.5 0.05
  rotor_inertia 3e-5
  supply 48
  encoder 4096
