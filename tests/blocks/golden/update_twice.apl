state p[1..2] = 0
every setpoint:
    input a
    p[1] := a
    p[2] := a
    for i in 1..2:
        p[i] := p[i] + 1
