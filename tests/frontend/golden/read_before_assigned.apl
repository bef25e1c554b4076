input q
output y
vec3 w[0..6]
w[0] = vec3(q, 0, 0)
for i in 1..6:
    w[i] = w[i+1]
y = w[6].x
