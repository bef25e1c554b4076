input q
output y
y = q +* 2
