robot units
tool 0 0 100mm 0 0 90deg
joint revolute a
 dh 0 90deg 0.1m 0
 limits -170deg 170deg
 vel_max 180deg/s
 home 10deg
joint prismatic b
 dh 0 0 0 0
 limits 50mm 1m
 vel_max 250mm/s
 mass 1e-310
