let G = s^0.5
