# dsl-examples/riccati.mu — matrix equations (riccati crate)
let A = [0 1; -2 -3]
let B = [0; 1]
let Q = [10 0; 0 1]
let X  = care(A, B, Q, 1)                     # A'X + XA − XBR⁻¹B'X + Q = 0
let Xd = dare(A / 4, B, Q, 1)                 # discrete-time equation
let P  = lyap(A, B * B')                      # controllability Gramian
let K  = lqr(ss(A, B, [1 0], 0), Q, 1)
