input q[1..6], k
output y
y = q[k]
