# dsl-examples/norms.mu — system norms of a lightly damped mode (statespace::norm)
let wn = 2
let z  = 0.05
let G  = tf(wn^2, s^2 + 2*z*wn*s + wn^2)     # peak 1/(2ζ√(1−ζ²)) ≈ 10.01 near ω = wn
let ninf = hinfnorm(G)
let n2   = h2norm(G)
let T    = feedback(G, 0.5)
let nT   = hinfnorm(T)
