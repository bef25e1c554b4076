input q
const q = 2
output y
y = q
