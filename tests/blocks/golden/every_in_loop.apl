state p = 0
for i in 1..2:
    every setpoint:
        input a
        p := a
