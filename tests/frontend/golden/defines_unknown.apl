# -D Kpp=50
# -D m[7]=1
# -D q=2
# -D rbar[1]=0
# -D m=3
# -D Kp[1]=2
# -D 2x=1
const Kp = 100
const m[1..6] = (0, 17.4, 4.8, 0.82, 0.34, 0.09)
const rbar[1..2] = (vec3(0, 0, 0), vec3(1, 0, 0))
input q
output y
y = q*Kp*m[1]*rbar[1].x
