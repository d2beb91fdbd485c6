param a = ureal(nominal: 1, percent: 10)
plant G = tf(1, s + a)
export Kc = codegen(G, ts: 0.001)
