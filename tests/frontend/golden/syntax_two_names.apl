input q
output y
let y = q
