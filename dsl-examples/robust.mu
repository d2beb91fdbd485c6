# dsl-examples/robust.mu — robust stability and perturbed step responses with known answers
# k/(s+1)^3 in unit feedback, k = 4 ± 2: unstable at k = 8 (ω = √3), so the margin is 2
param k = ureal(nominal: 4, plusminus: 2)
let L  = tf(k, (s + 1)^3)
let rs = robstab(feedback(L, 1))
# ωn² / (s² + c s + ωn²) with ωn = 2 and damping c = 1.6 ± 10 % (ζ = 0.4 nominal)
param c = ureal(nominal: 1.6, percent: 10)
let H  = tf(4, s^2 + c*s + 4)
let st = step(H, perturb: [0%, 25%], t_final: 12, samples: 4001)
