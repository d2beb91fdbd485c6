let C = pid(kp: 1, ki: 0.5, kd: 0.1)
