input q
output y
x = q
x[1] = q
y = x
