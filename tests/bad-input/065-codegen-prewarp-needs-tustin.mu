let K = ss(-1, 1, 1, 0)
export Kc = codegen(K, ts: 0.001, method: "zoh", prewarp: 10)
