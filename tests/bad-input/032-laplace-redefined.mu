let s = 3
