let M = load("big.csv)
