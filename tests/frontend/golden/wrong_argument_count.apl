def rot(c, s, alpha) = mat3(c, -s*cos(alpha), s*sin(alpha), s, c*cos(alpha), -c*sin(alpha), 0, sin(alpha), cos(alpha))
input c, s
output y[1..2]
y[1] = rot(c, s)[1, 1]
y[2] = dot(vec3(c, s, 0))
