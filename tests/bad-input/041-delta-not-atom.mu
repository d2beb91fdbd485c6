delta D = tf(1, s + 1)
