state p = 0
p := 1
every setpoint:
    output y
    y = p
