# dsl-examples/primitives.mu — every binding is a value or a job; jobs land in the report by name
let A  = [0 1; -1/16 -10]
let B  = [0; 1.2]
let G  = ss(A, B, [1 0], 0)
let H  = tf(1.2, s^2 + 10*s + 1/16)          # s is the Laplace variable
let M  = [1+2j, 0.5; -1j, 3]                  # complex literals
let Big = load("big.csv")                     # CSV next to the .mu file; load("m.mat", "A") reads MATLAB v5
let n   = hinfnorm(G)
let h2  = h2norm(G)
let ric = care(A, B, eye(2), 1)
let k   = lqr(G, eye(2), 1)
let m   = mussv(M, [full(1,1), full(1,1)])    # blocks: full(r,c), rep(k) complex repeated, real(k) real repeated
let hs  = hsvd(G)
let Gr  = balred(G, order: 1)
let Gh  = hankelmr(G, order: 1)
let st  = step(feedback(H, 1), t_final: 10)
