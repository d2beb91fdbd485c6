let p = load('big.csv')
