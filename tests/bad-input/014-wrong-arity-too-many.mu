let G = tf(1, s + 1)
let n = hinfnorm(G, 2, 3)
