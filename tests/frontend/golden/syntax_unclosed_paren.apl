input q
output y
y = (q + 1
z = q
