input q
const k = 2*q
output y
y = k
