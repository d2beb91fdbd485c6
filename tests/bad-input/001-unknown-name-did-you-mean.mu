let G = tf(1, s + 1)
let H = Gg * 2
