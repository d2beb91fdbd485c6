let x = zebra + 1
