robot r
joint revolute
 dh 0 -pi/2 0 3*pi/4
 limits -2*pi pi
 mass 1e39
