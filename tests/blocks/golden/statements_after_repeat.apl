state p = 0
every setpoint:
    input a
    repeat 4:
        p := p + a
    output y
    y = p
