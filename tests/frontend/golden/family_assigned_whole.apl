input q[1..3]
output y
vec3 w[1..2]
x = q
w = vec3(0, 0, 0)
y = q[1]
