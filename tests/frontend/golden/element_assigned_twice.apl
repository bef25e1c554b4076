input q
output y
vec3 w[0..1]
w[0] = vec3(q, q, q)
w[0] = vec3(0, 0, 0)
y = w[0].x
