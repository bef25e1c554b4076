input q
output y
w[1] = vec3(q, q, q)
y = q
