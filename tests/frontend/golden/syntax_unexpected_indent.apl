input q
output y
    y = q
