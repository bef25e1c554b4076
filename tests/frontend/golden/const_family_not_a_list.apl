const m[1..2] = 5
input q
output y
y = m[1]*q
