let G = tf(1, s + 1)
let y = lsim(G, u: sine(omega: 1.5, amplitude: 1), dt: 0.01)
