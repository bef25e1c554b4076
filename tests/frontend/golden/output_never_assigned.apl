input q
output tau[1..6], y, t[1..2]
tau[2] = q
tau[5] = q
t[1] = q
t[2] = q
