input q
output y
y = q $ 2
x = q^2
