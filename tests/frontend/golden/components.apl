input q
output y[1..4]
v = vec3(q, q, q)
M = diag(q, q, q)
y[1] = v.w
y[2] = v[4]
y[3] = M[1]
y[4] = M[3, 4]
