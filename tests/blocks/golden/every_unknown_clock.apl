state p = 0
every tick:
    input a
    p := a
