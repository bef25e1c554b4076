state p = 0
every setpoint:
    input a
    p := a
every setpoint:
    output y
    y = p
