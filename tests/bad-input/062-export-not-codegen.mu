let K = ss(-1, 1, 1, 0)
export Kc = hinfnorm(K)
