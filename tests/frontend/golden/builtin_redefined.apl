const z = 1
def cross(a, b) = a
input q
output y
y = q
