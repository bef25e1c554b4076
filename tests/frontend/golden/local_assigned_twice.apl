input q
output y
x = q*2
x = q*3
y = x
