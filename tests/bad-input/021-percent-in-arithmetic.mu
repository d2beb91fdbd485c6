let x = 1 + 15%
