const Kp = 100
input q
output y
Kp = 50
y = Kp*q
