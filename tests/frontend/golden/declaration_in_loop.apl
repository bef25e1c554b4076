input q
output y
for i in 1..2:
    const k = 2
    input p
y = q
