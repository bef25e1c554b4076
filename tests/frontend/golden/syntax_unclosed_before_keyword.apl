input q
output y
y = (q + 1
for i in 1..2:
    x = 1 +
