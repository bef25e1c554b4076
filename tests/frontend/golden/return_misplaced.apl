def f(x):
    return x
    y = x
input q
output y
return q
y = f(q)
