input qd[1..6]
output y
y = qdd[1]*2
