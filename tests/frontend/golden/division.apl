const h = 0
input q, p
output y[1..3]
y[1] = q/p
y[2] = q/h
y[3] = q/2
