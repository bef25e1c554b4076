state p = 0
every setpoint:
    input a
    output y
    x = a
    x := a + 1
    y = x + p
