def f(x, x) = x
def g(pi) = pi
input q
output y
y = f(q, q) + g(q)
