let plant = 3
