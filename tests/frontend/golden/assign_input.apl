input q[1..2]
output y
q[1] = 0
y = q[2]
