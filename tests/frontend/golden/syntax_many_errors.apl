# every syntax error of the file is reported, each statement once
input q[1..6]
output tau[1..6]
const Kp = 100 100
for i in 1..6:
    tau[i] = Kp*(q[i] - )
def f(x:
    return x
tau[1] = q[1]]
