state p = 0
every setpoint:
    input a
    p := a
    repeat 4:
        output y
        y = p
        repeat 2:
            p := p + 1
