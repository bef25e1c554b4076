input q
output y[1..2]
for i in 1..2:
    i = 3
    y[i] = q
