param k = ureal(nominal: 4, plusminus: 2)
let rs = robstab(feedback(tf(k, (s + 1)^3), 1), omega: [1e3, 1e-3, 200])
