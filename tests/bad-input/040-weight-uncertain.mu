param a = ureal(nominal: 1, percent: 10)
weight W = tf(1, s + a)
