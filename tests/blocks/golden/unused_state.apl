state p = 0
state unused = 1
every setpoint:
    input a
    output y
    y = a + p
    p := a
