const m[1..6] = (0, 17.4, 4.8, 0.82, 0.34)
input q
output y
y = m[1]*q
