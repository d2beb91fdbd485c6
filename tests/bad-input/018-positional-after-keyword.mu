let G = tf(1, s + 1)
let st = step(sys: G, 10)
