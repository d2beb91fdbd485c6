let G = tf(1, s + 1)
design K = feedback(G, 1)
