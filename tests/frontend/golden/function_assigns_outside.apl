input q
output y[1..2]
def f(x):
    y[1] = x
    return x
y[2] = f(q)
