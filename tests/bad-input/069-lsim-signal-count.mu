let G = ss(-eye(2), eye(2), eye(2), 0)
let r = square(period: 4, amplitude: 1)
let y = lsim(G, u: r, t_final: 20, dt: 0.01)
