let x = 1 }
