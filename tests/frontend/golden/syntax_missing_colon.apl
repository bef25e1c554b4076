input q[1..3]
output y[1..3]
for i in 1..3
    y[i] = q[i]
