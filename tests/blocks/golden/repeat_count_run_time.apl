state p = 0
every setpoint:
    input n
    p := n
    repeat n:
        output y
        y = p
