# semantic errors are all reported, in source order
input q[1..6]
output tau[1..6]
x = q[0] + undefined
tau[1] = cross(q[1], q[2])
tau[1] = 1
tau[7] = 2
