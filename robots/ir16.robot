# ir16 — an industrial six-axis welding arm of the 16 kg / 1.6 m class (the
# geometry and joint ranges of a KUKA KR 16-class arm; not a vendor model).
# Standard DH: shoulder offset 0.26 m at 0.675 m, upper arm 0.68 m, elbow
# offset 0.035 m, forearm 0.67 m, wrist centre to flange 0.158 m. At q = 0
# the arm is stretched forward (x) at shoulder height; positive A2 lowers the
# upper arm; A2 = -90 deg, A3 = +90 deg is the upright "home" with the forearm
# horizontal; A5 = +90 deg points the flange down.
# Joint ranges and speeds of the class: A1 +-185 deg, A2 -155/+35, A3 -130/+154,
# A4 +-350, A5 +-130, A6 +-350; 156 deg/s on A1-A3, 330 deg/s on A4-A5,
# 615 deg/s on A6.
# Masses: 172 kg moving (carousel 80, upper arm 40, elbow housing with the
# wrist motors 25, forearm 20, wrist 6, flange 1; the 60 kg base is fixed).
# Centres of mass and inertias are engineering estimates (boxes and tubes).
# Drives: servos modelled as DC motors behind cycloidal/harmonic gears on an
# 80 V DC bus (what the CAN data base carries: +-82 V commands, +-164 A,
# 16-bit speeds; a 560 V industrial bus would not fit it): A1-A3 0.2 N m/A,
# 0.5 ohm, 140/140/120:1, rotor 3.5e-4 kg m^2 (6.9 kg m^2 reflected on A1);
# A4-A5 0.15 N m/A, 1 ohm, 65:1; A6 0.1 N m/A, 1.5 ohm, 36:1. Encoders 4096
# counts per motor revolution (11 urad at A1: 13 um at 1.2 m).
# Friction at the joint of the order identified on industrial arms of this
# class (Coulomb 12-15 N m on the main axes, 1.5-3 N m on the wrist, viscous
# 1-15 N m s/rad): the main axes' Coulomb friction is ~2 % of their
# gravity load, the wrist's is comparable to the torch's own moment.
# Torch: a 3.5 kg water-cooled MIG/MAG torch with its neck and collision
# sensor, TCP 0.35 m along the flange axis; 0.3 kg of wire and hose as payload.
robot ir16
gravity 0 0 -9.81
task pose
tool 0 0 0.35  0 0 0
work_origin 1.1 0 0.35  0 0 0
torch_mass 3.5
torch_com 0 0 0.14
torch_inertia 0.03 0.03 0.004 0 0 0
payload_mass 0.3
payload_com 0 0 0.1
payload_inertia 0 0 0 0 0 0

joint revolute A1
  dh 0.26 -pi/2 0.675 0
  limits -185*pi/180 185*pi/180
  vel_max 2.72
  home 0
  mass 80
  com -0.16 0.225 0
  inertia 3.0 2.5 3.0 0 0 0
  motor 0.5 0.001 0.2 0.2 140
  friction 15 12
  rotor_inertia 3.5e-4
  supply 80
  encoder 4096

joint revolute A2
  dh 0.68 0 0 0
  limits -155*pi/180 35*pi/180
  vel_max 2.72
  home -pi/2
  mass 40
  com -0.34 0 0.12
  inertia 0.5 2.2 2.2 0 0 0
  motor 0.5 0.001 0.2 0.2 140
  friction 15 15
  rotor_inertia 3.5e-4
  supply 80
  encoder 4096

joint revolute A3
  dh 0.035 -pi/2 0 -pi/2
  limits -130*pi/180 154*pi/180
  vel_max 2.72
  home pi/2
  mass 25
  com -0.02 0 0.05
  inertia 0.6 0.6 0.4 0 0 0
  motor 0.5 0.001 0.2 0.2 120
  friction 8 10
  rotor_inertia 3.5e-4
  supply 80
  encoder 4096

joint revolute A4
  dh 0 pi/2 0.67 0
  limits -350*pi/180 350*pi/180
  vel_max 5.76
  home 0
  mass 20
  com 0 -0.3 0
  inertia 0.8 0.1 0.8 0 0 0
  motor 1.0 0.001 0.15 0.15 65
  friction 2 3
  rotor_inertia 6e-5
  supply 80
  encoder 4096

joint revolute A5
  dh 0 -pi/2 0 0
  limits -130*pi/180 130*pi/180
  vel_max 5.76
  home pi/2
  mass 6
  com 0 0 0.02
  inertia 0.03 0.03 0.02 0 0 0
  motor 1.0 0.001 0.15 0.15 65
  friction 2 3
  rotor_inertia 6e-5
  supply 80
  encoder 4096

joint revolute A6
  dh 0 0 0.158 0
  limits -350*pi/180 350*pi/180
  vel_max 10.73
  home 0
  mass 1
  com 0 0 -0.02
  inertia 0.002 0.002 0.003 0 0 0
  motor 1.5 0.001 0.1 0.1 36
  friction 1 1.5
  rotor_inertia 6e-5
  supply 80
  encoder 4096
