let G = tf(1, s + 1)
plant G = tf(2, s + 3)
