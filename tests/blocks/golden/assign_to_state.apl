state p = 0
every setpoint:
    input a
    output y
    p = a
    y = p
