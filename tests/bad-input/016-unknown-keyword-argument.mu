let G = tf(1, s + 1)
let Gr = balred(G, ordr: 1)
