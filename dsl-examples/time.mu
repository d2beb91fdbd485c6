# dsl-examples/time.mu — time responses (statespace::time)
let P  = tf(1, s^2 + 0.8*s + 1)
let T  = feedback(2 * P, 1)
let st = step(T, t_final: 20)
let t  = [0 0.5 1 1.5 2 2.5 3 3.5 4 4.5 5]
let u  = [0 1 1 1 1 0 0 0 0 0 0]'
let ls = lsim(P, u, t)
