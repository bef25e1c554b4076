def f(x):
    x = 2
    return x
input q
output y
y = f(q)
