const rbar[1..2] = (vec3(0, 0, 0), 0.5)
input q
output y
y = rbar[1].x*q
