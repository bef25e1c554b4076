input q[1..2]
output y[1..2]
for i in 1..2:
        y[i] = q[i]
    x = 1
