input q
output y
y = sin(q)
