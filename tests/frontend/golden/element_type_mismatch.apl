input q
output y
vec3 w[1..2]
w[1] = q
w[2] = vec3(q, q, q)
y = w[2].x
