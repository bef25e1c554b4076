input q
output y
vec3 v
v = vec3(q, q, q)
y = v.x
