input q
output y
y = vec3(q, q,
