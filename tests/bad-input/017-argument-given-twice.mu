let G = tf(1, s + 1)
let Gr = balred(G, 1, order: 2)
