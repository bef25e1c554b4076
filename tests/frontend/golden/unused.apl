const Kp = 100
const unused_gain = 3
input q[1..3], p
output y
def helper(x) = x*2
vec3 w[1..2]
t = q[1]*Kp
y = q[2]
