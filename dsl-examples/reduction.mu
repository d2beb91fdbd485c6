# dsl-examples/reduction.mu — model reduction (reduce crate)
let G  = tf(1, s + 1) * tf(10, s + 10) * tf(100, s + 100)   # three real poles
let hs = hsvd(G)
let G2 = balred(G, order: 2)
let G1 = hankelmr(G, order: 1)
let e  = hinfnorm(G - G2)                    # measured error, below the bound 2·σ₃
