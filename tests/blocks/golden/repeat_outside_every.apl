state p = 0
repeat 4:
    p := p + 1
every setpoint:
    output y
    y = p
