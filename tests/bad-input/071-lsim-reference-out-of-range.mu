let G = tf(1, s + 1)
let y = lsim(G, u: constant(1), t_final: 5, reference: 2)
