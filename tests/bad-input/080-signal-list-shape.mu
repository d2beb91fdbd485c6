let G = tf(1, s + 1)
let u = [sine(omega: 1), square(period: 2); constant(0), constant(1)]
