param a = ureal(nominal: 2)
