state p = 0
every setpoint:
    input a
    output w
    p := a
    repeat 2:
        output y[1..2]
        y[1] = p
