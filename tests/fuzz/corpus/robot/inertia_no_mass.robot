robot r
task pose
joint revolute j
 dh 0 0 0 0
 limits -1 1
 inertia 1 1 1 0 0 0
