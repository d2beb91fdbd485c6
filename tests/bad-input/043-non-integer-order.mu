let G = tf(1, s + 1)
let Gr = hankelmr(G, order: 1.5)
