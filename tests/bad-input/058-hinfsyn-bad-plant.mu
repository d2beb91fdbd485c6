let n = 3
let K = hinfsyn(n, nmeas: 1, ncon: 1)
