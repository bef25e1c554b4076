input q
output y
y = q + vec3(1, 2, 3)
