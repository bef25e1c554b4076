input q[1..3]
output y
y = 2*q
