state p = 0
every setpoint:
    output y
    y = p
    for i in 1..2:
        repeat 4:
            p := p + 1
