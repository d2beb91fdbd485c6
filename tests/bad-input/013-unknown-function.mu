let G = tf(1, s + 1)
let n = hinfnrm(G)
