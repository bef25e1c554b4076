input q
output y
v = vec3(q, 0, 0)
R = diag(1, 2, 3)
y = (v*R).x
