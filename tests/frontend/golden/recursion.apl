def f(x) = 2*f(x)
input q
output y
y = f(q)
