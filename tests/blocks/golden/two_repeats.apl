state p = 0
every setpoint:
    input a
    repeat 4:
        p := p + a
    repeat 2:
        p := p + 1
