let st = step(tf(1, s + 1), t_final: 10, amplitude: 0)
