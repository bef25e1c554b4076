def f(x) = x
input q
output y[1..2]
t = q
y[1] = t(2)
y[2] = f + 1
