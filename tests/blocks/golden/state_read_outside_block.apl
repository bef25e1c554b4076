state p = 1
const k = p
every setpoint:
    input a
    output y
    y = a*k
    p := a
