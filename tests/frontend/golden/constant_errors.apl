const a = sqrt(-2)
const b = 1e300*1e300
const c = 1/(2 - 2)
input q
output y
y = q
