let G = tf(1, s + 1)
let u = G * sine(omega: 1)
