# -D ticks=0
const ticks = 28
state p = 0
every setpoint:
    input a
    p := a
    repeat ticks:
        output y
        y = p
