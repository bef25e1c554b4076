input q[1..6]
output y
y = q[1.5]
