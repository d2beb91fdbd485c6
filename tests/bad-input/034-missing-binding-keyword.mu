G = tf(1, s + 1)
