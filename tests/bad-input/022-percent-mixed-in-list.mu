param a = ureal(nominal: 1, percent: 10)
let G = tf(1, s + a)
let st = step(G, perturb: [0%, 5, 10%])
