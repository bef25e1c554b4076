def f(a, b) = a*b
input q[1..3]
output y
v = vec3(q[1], q[2], q[3])
y = f(v, v).x
