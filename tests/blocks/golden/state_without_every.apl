input a
output y
state p = 0
y = a
