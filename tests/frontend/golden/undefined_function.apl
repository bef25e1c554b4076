input q
output y
y = crss(vec3(q, q, q), vec3(1, 0, 0)).x
