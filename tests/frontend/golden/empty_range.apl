input q[6..1]
output y
y = 0
