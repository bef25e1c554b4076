input q[1..3]
output y[1..4]
v = vec3(1, 2, 3)
t = q[1]
y[1] = q[v]
y[2] = t[1]
y[3] = q[1, 2]
y[4] = diag(1, 2, 3)[1, 2, 3]
