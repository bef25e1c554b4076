state p = 0
every setpoint:
    input a
    output y
    y = a + p
    p := a
state q = y
