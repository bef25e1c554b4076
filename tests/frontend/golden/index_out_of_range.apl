input q[1..6]
output tau[1..6]
for i in 1..6:
    tau[i] = q[i+1]
