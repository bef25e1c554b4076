state p[1..2] = 0
state s = 0
def bump(x):
    s := x
    return x
every setpoint:
    input a
    output y
    y = bump(a)
    p := a
    s[1] := a
    p[3] := a
    p[1] := vec3(a, a, a)
    undeclared := a
