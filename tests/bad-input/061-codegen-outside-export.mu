let K = ss(-1, 1, 1, 0)
let Kc = codegen(K, ts: 0.001)
