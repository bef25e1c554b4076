input a
output y
state p = 0
every setpoint:
    p := a
    y = p
