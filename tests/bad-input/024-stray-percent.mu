let x = % 3
