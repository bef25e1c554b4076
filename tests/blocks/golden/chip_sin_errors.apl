every setpoint:
    input a
    output y
    y = chip_sin(vec3(a, a, a)) + chip_cos(a, a)
