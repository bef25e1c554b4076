every setpoint:
    input a
    output y
    y = a
    state inner = 0
state v = vec3(1, 2, 3)
state w[1..3] = (1, 2)
state r = sin(2)
state u = r
state p[1..2] = 0
state q = 0
