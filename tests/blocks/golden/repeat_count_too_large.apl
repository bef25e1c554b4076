state p = 0
every setpoint:
    input a
    p := a
    repeat 70000:
        output y
        y = p
