const ticks = 2.5
state p = 0
every setpoint:
    input a
    p := a
    repeat ticks:
        output y
        y = p
