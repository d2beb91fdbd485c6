let P = ss(-1, [1 1], [1; 1], 0)
let K = ss(-1, [1 1], 1, 0)
let L = lft(P, K, nmeas: 1, ncon: 1)
