let H = G * 2
let G = tf(1, s + 1)
